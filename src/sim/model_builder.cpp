#include "model_builder.hpp"

#include <cmath>
#include <locale>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/mesh.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::sim::detail {
namespace {

/// An MJCF writer with round-trip number formatting (%.17g), independent of the global locale,
/// so that the same Scene always compiles to the same model.
class Xml {
 public:
  Xml() {
    out_.imbue(std::locale::classic());
    out_.precision(17);
  }
  Xml& operator<<(const std::string& s) {
    out_ << s;
    return *this;
  }
  Xml& operator<<(const char* s) {
    out_ << s;
    return *this;
  }
  Xml& operator<<(double v) {
    out_ << v;
    return *this;
  }
  Xml& operator<<(char c) {
    out_ << c;
    return *this;
  }
  Xml& operator<<(int v) {
    out_ << v;
    return *this;
  }
  /// ` name="x y z"`
  Xml& attr(const char* name, const Eigen::Vector3d& v) {
    out_ << ' ' << name << "=\"" << v.x() << ' ' << v.y() << ' ' << v.z() << '"';
    return *this;
  }
  Xml& attr(const char* name, const Eigen::Vector4d& v) {
    out_ << ' ' << name << "=\"" << v[0] << ' ' << v[1] << ' ' << v[2] << ' ' << v[3] << '"';
    return *this;
  }
  Xml& attr(const char* name, double v) {
    out_ << ' ' << name << "=\"" << v << '"';
    return *this;
  }
  Xml& attr(const char* name, const std::string& v) {
    out_ << ' ' << name << "=\"" << v << '"';
    return *this;
  }
  /// ` pos="…" quat="w x y z"`
  Xml& pose(const Pose& p) {
    attr("pos", Eigen::Vector3d(p.translation()));
    const Eigen::Quaterniond q(p.linear());
    return attr("quat", Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void requirePositive(double value, const std::string& what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s << "sim: " << what << " must be a finite number > 0, got " << value;
    throw InputError(ExitCode::kInvalidContent, s.str());
  }
}

std::string objectLabel(const SceneObject& o, int i) {
  return "object " + std::to_string(i) + " ('" + o.name + "')";
}

/// Friction triple: sliding, torsional, rolling (MuJoCo's defaults for the last two).
std::string friction(double sliding) {
  Xml x;
  x << sliding << " 0.005 0.0001";
  return x.str();
}

}  // namespace

std::string objectBodyName(int index) { return "obj" + std::to_string(index); }
std::string objectTextureName(int index) { return "tex_obj" + std::to_string(index); }
std::string armJointName(int index) { return "arm_j" + std::to_string(index); }

Pose homePose(const Scene& scene, const SimOptions& options) {
  Pose home = Pose::Identity();
  home.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  home.translation() = scene.robot.base_xyz + options.home_xyz;
  return home;
}

namespace {

/// `<compiler>`, `<option>`, `<size>`, `<statistic>` and `<visual>`: the physics options and
/// the offscreen camera's buffer and clip planes.
void writeHeader(Xml& x, const Scene& scene, const SimOptions& opt) {
  const Camera& cam = scene.camera;
  x << "<mujoco model=\"tableclear\">\n";
  // The arm's bodies carry explicit <inertial>s (the URDF's), which "true" would override.
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"" << (opt.arm.robot ? "auto" : "true")
    << "\"/>\n";
  x << "  <option";
  x.attr("timestep", opt.timestep_s);
  x << " integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\" gravity=\"0 0 -9.81\""
    << " iterations=\"" << opt.solver_iterations << "\"/>\n";
  x << "  <size njmax=\"" << opt.max_constraints << "\" nconmax=\"" << opt.max_contacts << "\"/>\n";
  // extent = 1 makes visual.map.znear / zfar metres (MuJoCo scales them by the extent).
  x << "  <statistic extent=\"1\"";
  x.attr("center", Eigen::Vector3d(scene.table.center.x(), scene.table.center.y(), 0.0));
  x << "/>\n";
  x << "  <visual>\n    <global";
  x.attr("offwidth", cam.width).attr("offheight", cam.height);
  x << "/>\n    <map";
  x.attr("znear", opt.camera.znear_m).attr("zfar", opt.camera.zfar_m);
  x << "/>\n    <quality shadowsize=\"0\"";
  x.attr("numslices", opt.camera.cylinder_slices);
  x << "/>\n    <headlight ambient=\"0.3 0.3 0.3\" diffuse=\"0.3 0.3 0.3\" specular=\"0 0 0\"/>\n";
  x << "  </visual>\n";
}

/// The vertices of a mesh object's convex hull that its triangles use.
/// \throws InputError for a non-finite vertex or a mesh that encloses no volume.
std::vector<Eigen::Vector3d> meshHullVertices(const SceneObject& o, int i) {
  for (const auto& v : o.mesh.vertices) {
    if (!v.allFinite()) {
      throw InputError(ExitCode::kInvalidContent, "sim: " + objectLabel(o, i) + ": mesh '" +
                                                      o.mesh_file + "' has a non-finite vertex");
    }
  }
  std::string why;
  const TriangleMesh hull = convexHull(o.mesh.vertices, &why);
  if (hull.empty()) {
    throw InputError(ExitCode::kInvalidContent, "sim: " + objectLabel(o, i) + ": mesh '" +
                                                    o.mesh_file + "' encloses no volume (" + why +
                                                    ")");
  }
  std::vector<Eigen::Vector3d> hv;
  std::vector<bool> used(hull.vertices.size(), false);
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(t[k])] = true;
  for (size_t k = 0; k < hull.vertices.size(); ++k)
    if (used[k]) hv.push_back(hull.vertices[k]);
  return hv;
}

/// Mesh objects: their convex hull's vertices only, so MuJoCo simulates the hull (MuJoCo 2.2.2
/// rejects meshes whose faces are not consistently oriented, which many real meshes are not).
/// The hull is computed here as well, to reject a flat mesh with a clear message. Returns each
/// object's hull vertices (empty for other shapes).
std::vector<std::vector<Eigen::Vector3d>> writeMeshAssets(Xml& x, const Scene& scene,
                                                          BuiltModel* built) {
  std::vector<std::vector<Eigen::Vector3d>> hull_vertices(scene.objects.size());
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const SceneObject& o = scene.objects[static_cast<size_t>(i)];
    if (o.shape != ShapeType::kMesh) continue;
    std::vector<Eigen::Vector3d>& hv = hull_vertices[static_cast<size_t>(i)];
    hv = meshHullVertices(o, i);
    x << "    <mesh name=\"mesh" << i << "\" vertex=\"";
    for (const auto& v : hv) x << v.x() << ' ' << v.y() << ' ' << v.z() << ' ';
    x << "\"/>\n";
    built->notes.push_back(objectLabel(o, i) +
                           " is a mesh: simulated and rendered by its convex hull (" +
                           std::to_string(hv.size()) + " vertices)");
  }
  return hull_vertices;
}

/// Textures for stereo (SimOptions::textured): declared flat here, their texels are written by
/// World from texture_seed after compiling (MuJoCo 2.2.2's own random marks are not seeded by
/// us). 2d textures on boxes/cylinders are mapped by the geom's local x, y: top faces (what
/// the camera sees of a table scene) get the full pattern; texuniform makes texrepeat a count
/// per metre, so 1024 texels per metre on the table, 256 per 0.25 m on objects (≈ 1 mm).
void writeTextureAssets(Xml& x, const Scene& scene) {
  x << "    <texture name=\"" << kTableTexture
    << "\" type=\"2d\" builtin=\"flat\" width=\"1024\" height=\"1024\" rgb1=\"1 1 1\"/>\n";
  x << "    <material name=\"mat_table\" texture=\"" << kTableTexture
    << "\" texuniform=\"true\" texrepeat=\"1 1\" specular=\"0\" shininess=\"0\"/>\n";
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    x << "    <texture name=\"" << objectTextureName(i)
      << "\" type=\"2d\" builtin=\"flat\" width=\"256\" height=\"256\" rgb1=\"1 1 1\"/>\n";
    x << "    <material name=\"mat_obj" << i << "\" texture=\"" << objectTextureName(i)
      << "\" texuniform=\"true\" texrepeat=\"4 4\" specular=\"0\" shininess=\"0\"/>\n";
  }
}

/// The light above the table and the scene camera (cam_pose: cameraPose of scene.camera).
void writeLightAndCamera(Xml& x, const Scene& scene, const Pose& cam_pose) {
  const Camera& cam = scene.camera;
  // optical: z forward, y down → MuJoCo: −z forward, y up
  const Eigen::Vector3d cam_x = cam_pose.linear().col(0);
  const Eigen::Vector3d cam_up = -cam_pose.linear().col(1);
  x << "    <light directional=\"true\" castshadow=\"false\" diffuse=\"0.6 0.6 0.6\"";
  x.attr("pos", Eigen::Vector3d(scene.table.center.x(), scene.table.center.y(), 3.0));
  x << " dir=\"0 0 -1\"/>\n";
  x << "    <camera";
  x.attr("name", std::string(kCamera)).attr("pos", cam.xyz);
  x << " xyaxes=\"" << cam_x.x() << ' ' << cam_x.y() << ' ' << cam_x.z() << ' ' << cam_up.x() << ' '
    << cam_up.y() << ' ' << cam_up.z() << '"';
  x.attr("fovy", cam.fovy_deg);
  x << "/>\n";
}

/// The floor, hidden from the camera (pixels beyond the table see nothing), catches what falls;
/// the table is a static slab, its top at z = 0.
void writeFloorAndTable(Xml& x, const Scene& scene, const SimOptions& opt) {
  x << "    <geom name=\"floor\" type=\"plane\" size=\"10 10 0.1\"";
  x.attr("pos", Eigen::Vector3d(0.0, 0.0, -opt.table_height_m));
  x << " group=\"" << kGroupFloor << "\"";
  x.attr("friction", friction(opt.object_friction));
  x << "/>\n";

  requirePositive(scene.table.size.x(), "table.size[0]");
  requirePositive(scene.table.size.y(), "table.size[1]");
  x << "    <geom name=\"table\" type=\"box\" rgba=\"0.75 0.65 0.5 1\"";
  if (opt.textured) x << " material=\"mat_table\"";
  x.attr("size", Eigen::Vector3d(0.5 * scene.table.size.x(), 0.5 * scene.table.size.y(),
                                 0.5 * opt.table_thickness_m));
  x.attr("pos", Eigen::Vector3d(scene.table.center.x(), scene.table.center.y(),
                                -0.5 * opt.table_thickness_m));
  x.attr("friction", friction(opt.object_friction));
  x << "/>\n";
}

void writeBinWall(Xml& x, const char* name, const Eigen::Vector3d& centre,
                  const Eigen::Vector3d& half, const SimOptions& opt) {
  x << "    <geom name=\"" << name << "\" type=\"box\" rgba=\"0.3 0.3 0.35 1\"";
  x.attr("size", half).attr("pos", centre).attr("friction", friction(opt.object_friction));
  x << "/>\n";
}

/// The bin: Scene::bin.xyz is the centre of its floor's underside, size its outer extent; open top.
void writeBin(Xml& x, const Scene& scene, const SimOptions& opt) {
  const Eigen::Vector3d c = scene.bin.xyz;
  const Eigen::Vector3d s = scene.bin.size;
  requirePositive(s.x(), "bin.size[0]");
  requirePositive(s.y(), "bin.size[1]");
  requirePositive(s.z(), "bin.size[2]");
  const double w = opt.bin_wall_m;
  if (!(s.x() > 4 * w && s.y() > 4 * w && s.z() > 2 * w)) {
    throw InputError(ExitCode::kInvalidContent,
                     "sim: bin.size is too small for walls of " + std::to_string(w) + " m");
  }
  writeBinWall(x, "bin_floor", c + Eigen::Vector3d(0, 0, 0.5 * w),
               Eigen::Vector3d(0.5 * s.x(), 0.5 * s.y(), 0.5 * w), opt);
  for (int sign : {-1, 1}) {
    writeBinWall(x, sign < 0 ? "bin_wall_xn" : "bin_wall_xp",
                 c + Eigen::Vector3d(sign * 0.5 * (s.x() - w), 0, 0.5 * s.z()),
                 Eigen::Vector3d(0.5 * w, 0.5 * s.y(), 0.5 * s.z()), opt);
    writeBinWall(x, sign < 0 ? "bin_wall_yn" : "bin_wall_yp",
                 c + Eigen::Vector3d(0, sign * 0.5 * (s.y() - w), 0.5 * s.z()),
                 Eigen::Vector3d(0.5 * s.x() - w, 0.5 * w, 0.5 * s.z()), opt);
  }
}

/// Arm mode: contype 2, conaffinity 1. MuJoCo collides two geoms when either one's contype
/// shares a bit with the other's conaffinity: 2 & 1 = 0 between two arm geoms, while the scene's
/// contype 1 meets an arm geom's conaffinity 1. So arm geoms collide with everything but one
/// another. Rendered with the scene (group 0) unless ArmSimOptions::visible_to_camera is false.
void armGeomAttributes(Xml& x, const SimOptions& opt) {
  x << " group=\"" << (opt.arm.visible_to_camera ? 0 : kGroupGripper)
    << "\" contype=\"2\" conaffinity=\"1\"";
}

/// The palm and the two fingers on slide joints, in the frame of the enclosing gripper body
/// (the gripper frame), each line prefixed by `indent`.
void writeGripperParts(Xml& x, const SimOptions& opt, const std::string& indent) {
  const auto& g = opt.gripper;
  const bool arm = opt.arm.robot != nullptr;
  const double travel = 0.5 * (g.opening_m - g.closing_m);
  const double finger_y = 0.5 * (g.opening_m + g.finger_width_m);
  const double palm_h = g.height_m - g.finger_height_m;
  x << indent << "<geom name=\"" << kPalmGeom << "\" type=\"box\" rgba=\"0.2 0.2 0.2 1\"";
  if (arm) {
    armGeomAttributes(x, opt);
  } else {
    x << " group=\"" << kGroupGripper << "\"";
  }
  x.attr("size",
         Eigen::Vector3d(0.5 * g.depth_m, 0.5 * g.opening_m + g.finger_width_m, 0.5 * palm_h));
  x.attr("pos", Eigen::Vector3d(0, 0, -0.5 * (g.finger_height_m + palm_h)));
  x.attr("mass", opt.palm_mass_kg).attr("friction", friction(opt.finger_friction));
  x << "/>\n";
  for (int side : {1, -1}) {
    const std::string name = side > 0 ? kFingerLeft : kFingerRight;
    x << indent << "<body name=\"" << name << "\"";
    x.attr("pos", Eigen::Vector3d(0, side * finger_y, 0));
    x << ">\n"
      << indent << "  <joint name=\"" << name
      << "\" type=\"slide\" limited=\"true\" damping=\"50\"";
    x.attr("axis", Eigen::Vector3d(0, -side, 0));  // positive joint motion closes
    x << " range=\"0 " << travel << "\"/>\n";
    x << indent << "  <geom name=\"" << name
      << "\" type=\"box\" rgba=\"0.3 0.3 0.3 1\" condim=\"4\"";
    if (arm) {
      armGeomAttributes(x, opt);  // the fingers do not collide with the arm's links either
    } else {
      x << " group=\"" << kGroupGripper << "\"";
    }
    x.attr("size",
           Eigen::Vector3d(0.5 * g.depth_m, 0.5 * g.finger_width_m, 0.5 * g.finger_height_m));
    x.attr("mass", opt.finger_mass_kg).attr("friction", friction(opt.finger_friction));
    x << "/>\n" << indent << "</body>\n";
  }
}

/// The floating gripper: a free body welded to a mocap target (both start at home), fingers on
/// slide joints.
void writeGripper(Xml& x, const Scene& scene, const SimOptions& opt) {
  opt.gripper.validate();
  const Pose home = homePose(scene, opt);
  x << "    <body name=\"" << kGripperTarget << "\" mocap=\"true\"";
  x.pose(home);
  x << "/>\n";
  x << "    <body name=\"" << kGripperBody << "\"";
  x.pose(home);
  x << ">\n      <joint name=\"gripper_free\" type=\"free\"/>\n";
  writeGripperParts(x, opt, "      ");
  x << "    </body>\n";
}

/// Mass, centre of mass and inertia about it, all in one body's frame.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();

  /// Adds a part of mass m, centre c and inertia I (about c, body axes): the parallel-axis sum.
  void add(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& inertia_c) {
    if (!(m > 0.0)) return;
    const double total = mass + m;
    const Eigen::Vector3d new_com = (mass * com + m * c) / total;
    auto shifted = [&new_com](double mm, const Eigen::Vector3d& p, const Eigen::Matrix3d& i) {
      const Eigen::Vector3d d = p - new_com;
      return Eigen::Matrix3d(
          i + mm * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    inertia = shifted(mass, com, inertia) + shifted(m, c, inertia_c);
    com = new_com;
    mass = total;
  }
};

/// A solid collision shape at kArmLinkDensity: mass and inertia about its centre, shape axes.
void solidShape(const kinematics::CollisionShape& s, double* mass, Eigen::Matrix3d* inertia) {
  using Type = kinematics::CollisionShape::Type;
  const double rho = kArmLinkDensity;
  Eigen::Vector3d diag = Eigen::Vector3d::Zero();
  if (s.type == Type::kSphere) {
    const double r = s.size.x();
    *mass = rho * 4.0 / 3.0 * M_PI * r * r * r;
    diag.setConstant(0.4 * *mass * r * r);
  } else if (s.type == Type::kBox) {
    const Eigen::Vector3d l = s.size;
    *mass = rho * l.x() * l.y() * l.z();
    diag = *mass / 12.0 *
           Eigen::Vector3d(l.y() * l.y() + l.z() * l.z(), l.x() * l.x() + l.z() * l.z(),
                           l.x() * l.x() + l.y() * l.y());
  } else {
    const double r = s.size.x();
    const double h = s.size.z();
    *mass = rho * M_PI * r * r * h;
    const double side = *mass * (3.0 * r * r + h * h) / 12.0;
    diag = Eigen::Vector3d(side, side, 0.5 * *mass * r * r);
  }
  *inertia = diag.asDiagonal();
}

/// The mass properties of the links that move with frame `frame` (tool links excluded): each
/// link's URDF <inertial> when it has one, else its collision shapes as solids of
/// kArmLinkDensity; several links of one frame are summed (parallel axes).
MassProperties frameMass(const kinematics::RobotModel& robot, int frame) {
  MassProperties mp;
  for (const kinematics::LinkGeometry& link : robot.linkGeometry()) {
    if (link.frame != frame || link.tool) continue;
    if (link.has_inertial) {
      const Eigen::Matrix3d r = link.inertial.origin.linear();
      mp.add(link.inertial.mass_kg, link.inertial.origin.translation(),
             r * link.inertial.inertia * r.transpose());
      continue;
    }
    for (const kinematics::CollisionShape& s : link.shapes) {
      double m = 0.0;
      Eigen::Matrix3d i = Eigen::Matrix3d::Zero();
      solidShape(s, &m, &i);
      const Eigen::Matrix3d r = s.origin.linear();
      mp.add(m, s.origin.translation(), r * i * r.transpose());
    }
  }
  return mp;
}

/// The collision shapes of the (non-tool) links of frame `frame` as geoms; each is recorded in
/// built->arm_geoms with its link.
void writeLinkGeoms(Xml& x, const kinematics::RobotModel& robot, int frame, const SimOptions& opt,
                    const std::string& indent, BuiltModel* built) {
  using Type = kinematics::CollisionShape::Type;
  for (const kinematics::LinkGeometry& link : robot.linkGeometry()) {
    if (link.frame != frame || link.tool) continue;
    for (const kinematics::CollisionShape& s : link.shapes) {
      const std::string name = "arm_geom" + std::to_string(built->arm_geoms.size());
      built->arm_geoms.push_back({name, link.link});
      x << indent << "<geom name=\"" << name << "\"";
      if (s.type == Type::kSphere) {
        x << " type=\"sphere\"";
        x.attr("size", s.size.x());
      } else if (s.type == Type::kBox) {
        x << " type=\"box\"";
        x.attr("size", Eigen::Vector3d(0.5 * s.size));
      } else {
        x << " type=\"cylinder\" size=\"" << s.size.x() << ' ' << 0.5 * s.size.z() << '"';
      }
      x.pose(s.origin);
      x << " rgba=\"0.6 0.6 0.62 1\"";
      armGeomAttributes(x, opt);
      x.attr("friction", friction(opt.object_friction));
      x << "/>\n";
    }
  }
}

/// One moving body of the arm: joint k's hinge, its mass properties, its links' geoms.
void writeArmJointBody(Xml& x, const kinematics::RobotModel& robot, int k, const SimOptions& opt,
                       const std::string& indent, BuiltModel* built) {
  const kinematics::ChainJoint& j = robot.joints()[static_cast<size_t>(k)];
  x << indent << "<body name=\"arm_link" << k << "\"";
  x.pose(j.origin);
  x << ">\n" << indent << "  <joint name=\"" << armJointName(k) << "\" type=\"hinge\"";
  x.attr("axis", j.axis);
  x << " limited=\"true\" range=\"" << j.limits.lower << ' ' << j.limits.upper << '"';
  x.attr("damping", opt.arm.joint_damping).attr("armature", kArmArmature);
  x << "/>\n";
  MassProperties mp = frameMass(robot, k);
  if (!(mp.mass > 0.0)) {
    // A body with neither an <inertial> nor shapes: a token mass, so that MuJoCo accepts it.
    mp.mass = 1e-3;
    mp.com.setZero();
    mp.inertia = 1e-6 * Eigen::Matrix3d::Identity();
    built->notes.push_back("arm: joint '" + j.name +
                           "' moves no link with mass or shapes: given 1 g");
  }
  const Eigen::Matrix3d& i = mp.inertia;
  x << indent << "  <inertial";
  x.attr("pos", mp.com).attr("mass", mp.mass);
  x << " fullinertia=\"" << i(0, 0) << ' ' << i(1, 1) << ' ' << i(2, 2) << ' ' << i(0, 1) << ' '
    << i(0, 2) << ' ' << i(1, 2) << "\"/>\n";
  writeLinkGeoms(x, robot, k, opt, indent + "  ", built);
}

/// The arm (SimOptions::arm.robot): a static base body at the mount, a chain of hinged bodies,
/// and the simulator's gripper on the last at RobotModel::tipToTcp() (its frame the TCP).
void writeArm(Xml& x, const SimOptions& opt, BuiltModel* built) {
  opt.gripper.validate();
  const kinematics::RobotModel& robot = *opt.arm.robot;
  x << "    <body name=\"arm_base\"";
  x.pose(robot.mount());
  x << ">\n";
  writeLinkGeoms(x, robot, -1, opt, "      ", built);
  std::string indent = "      ";
  for (int k = 0; k < robot.dof(); ++k) {
    writeArmJointBody(x, robot, k, opt, indent, built);
    indent += "  ";
  }
  x << indent << "<body name=\"" << kGripperBody << "\"";
  x.pose(robot.tipToTcp());
  x << ">\n";
  writeGripperParts(x, opt, indent + "  ");
  built->arm_geoms.push_back({kPalmGeom, kPalmLinkName});
  x << indent << "</body>\n";
  for (int k = robot.dof() - 1; k >= 0; --k) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << "    </body>\n";
}

/// An object's visible geom: its shape, colour, material, mass.
/// \throws InputError for a non-positive size.
void writeObjectGeom(Xml& x, const SceneObject& o, int i, const std::string& label,
                     const SimOptions& opt) {
  x << "      <geom";
  switch (o.shape) {
    case ShapeType::kBox:
      requirePositive(o.size.x(), label + ": size[0]");
      requirePositive(o.size.y(), label + ": size[1]");
      requirePositive(o.size.z(), label + ": size[2]");
      x << " type=\"box\"";
      x.attr("size", Eigen::Vector3d(0.5 * o.size));
      break;
    case ShapeType::kCylinder:
      requirePositive(o.radius, label + ": radius");
      requirePositive(o.length, label + ": length");
      x << " type=\"cylinder\" size=\"" << o.radius << ' ' << 0.5 * o.length << '"';
      break;
    case ShapeType::kMesh:
      x << " type=\"mesh\" mesh=\"mesh" << i << '"';
      break;
  }
  Eigen::Vector4d rgba = o.rgba;
  if (!rgba.allFinite()) rgba = Eigen::Vector4d(0.6, 0.6, 0.6, 1.0);
  x.attr("rgba", Eigen::Vector4d(rgba.cwiseMax(0.0).cwiseMin(1.0)));
  if (opt.textured) x << " material=\"mat_obj" << i << '"';
  x.attr("mass", o.mass).attr("friction", friction(opt.object_friction));
  x << "/>\n";
}

/// Contact spheres (see the file comment of world.hpp): MuJoCo 2.2.2 collides cylinders and
/// meshes with boxes by MPR, one contact point per pair, so they rock and a flat-bottomed mesh
/// sinks ~7 mm into the table. Small massless spheres inside the surface at the rims / hull
/// vertices give exact multi-point support; they are not rendered (group 4 is hidden).
std::vector<Eigen::Vector3d> contactSpheres(const SceneObject& o, int i,
                                            const std::vector<Eigen::Vector3d>& hv,
                                            BuiltModel* built) {
  std::vector<Eigen::Vector3d> spheres;
  const double r = kContactSphereRadius;
  if (o.shape == ShapeType::kCylinder && o.radius > 2 * r && o.length > 2 * r) {
    for (int k = 0; k < kCylinderRimSpheres; ++k) {
      const double a = 2.0 * M_PI * k / kCylinderRimSpheres;
      for (double z : {-0.5 * o.length + r, 0.5 * o.length - r}) {
        spheres.emplace_back((o.radius - r) * std::cos(a), (o.radius - r) * std::sin(a), z);
      }
    }
  } else if (o.shape == ShapeType::kMesh) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : hv) centre += v;
    centre /= static_cast<double>(hv.size());
    if (hv.size() <= static_cast<size_t>(kMaxMeshSpheres)) {
      for (const auto& v : hv) {
        const Eigen::Vector3d in = centre - v;
        if (in.norm() > 2 * r) spheres.push_back(v + r * in.normalized());
      }
    } else {
      built->notes.push_back(
          objectLabel(o, i) + ": hull has more than " + std::to_string(kMaxMeshSpheres) +
          " vertices, so no contact spheres: it may rest a few mm into the table");
    }
  }
  return spheres;
}

/// Object i: a free body at its scene pose, its geom and its contact spheres.
/// \throws InputError for a non-positive mass or size, or a non-finite pose.
void writeObject(Xml& x, const SceneObject& o, int i,
                 const std::vector<Eigen::Vector3d>& hull_vertices, const SimOptions& opt,
                 BuiltModel* built) {
  const std::string label = objectLabel(o, i);
  requirePositive(o.mass, label + ": mass");
  if (!o.pose.matrix().allFinite()) {
    throw InputError(ExitCode::kInvalidContent, "sim: " + label + ": pose is not finite");
  }
  x << "    <body name=\"" << objectBodyName(i) << "\"";
  x.pose(o.pose);
  x << ">\n      <joint type=\"free\"/>\n";
  writeObjectGeom(x, o, i, label, opt);
  const double r = kContactSphereRadius;
  for (const auto& c : contactSpheres(o, i, hull_vertices, built)) {
    x << "      <geom type=\"sphere\" mass=\"0\" group=\"" << kGroupContact << "\"";
    x.attr("size", r).attr("pos", c).attr("friction", friction(opt.object_friction));
    x << "/>\n";
  }
  x << "    </body>\n";
}

/// Chessboard target (SimOptions::chessboard): a mocap body that collides with nothing, parked
/// out of sight; World::renderView moves it (in a copy of the state) for calibration views.
void writeChessboard(Xml& x, const ChessboardTarget& b) {
  const double sq = b.square_m;
  const int nx = b.cols + 1;  // squares
  const int ny = b.rows + 1;
  x << "    <body name=\"" << kChessboardBody << "\" mocap=\"true\"";
  x.attr("pos", Eigen::Vector3d(0, 0, kChessboardParkedZ));
  x << ">\n";
  // White plate, one square of border all round; its top at z = 0.002, the black squares'
  // top 0.1 mm above (kChessboardFaceZ), far more than the depth buffer resolves.
  // (MuJoCo needs a body mass even for a mocap body; it never moves by physics.)
  x << "      <geom type=\"box\" contype=\"0\" conaffinity=\"0\" rgba=\"0.95 0.95 0.95 1\" "
       "mass=\"0.5\"";
  x.attr("size", Eigen::Vector3d(0.5 * (nx + 2) * sq, 0.5 * (ny + 2) * sq, 0.002));
  x << "/>\n";
  for (int a = 0; a < nx; ++a) {
    for (int c = 0; c < ny; ++c) {
      if ((a + c) % 2 != 0) continue;
      x << "      <geom type=\"box\" contype=\"0\" conaffinity=\"0\" rgba=\"0.05 0.05 0.05 1\" "
           "mass=\"0\"";
      x.attr("size", Eigen::Vector3d(0.5 * sq, 0.5 * sq, 0.5 * (kChessboardFaceZ - 0.0015)));
      x.attr("pos", Eigen::Vector3d((a - 0.5 * (nx - 1)) * sq, (c - 0.5 * (ny - 1)) * sq,
                                    0.5 * (kChessboardFaceZ + 0.0015)));
      x << "/>\n";
    }
  }
  x << "    </body>\n";
}

/// The weld of the gripper to its mocap target and the fingers' motors.
void writeEqualityAndActuators(Xml& x, const SimOptions& opt) {
  if (!opt.arm.robot) {
    x << "  <equality>\n    <weld name=\"gripper_weld\" body1=\"" << kGripperBody << "\" body2=\""
      << kGripperTarget << "\" solref=\"0.02 1\"/>\n  </equality>\n";
  }
  x << "  <actuator>\n";
  for (const char* name : {kActuatorLeft, kActuatorRight}) {
    x << "    <motor name=\"" << name << "\" joint=\""
      << (std::string(name) == kActuatorLeft ? kFingerLeft : kFingerRight)
      << "\" ctrllimited=\"true\" ctrlrange=\"" << -opt.grip_force_n << ' ' << opt.grip_force_n
      << "\"/>\n";
  }
  x << "  </actuator>\n</mujoco>\n";
}

}  // namespace

BuiltModel buildModel(const Scene& scene, const SimOptions& opt) {
  BuiltModel built;
  const Pose cam_pose = cameraPose(scene.camera);  // first: it rejects a camera without direction
  Xml x;
  writeHeader(x, scene, opt);

  x << "  <asset>\n";
  const std::vector<std::vector<Eigen::Vector3d>> hull_vertices = writeMeshAssets(x, scene, &built);
  if (opt.textured) writeTextureAssets(x, scene);
  x << "  </asset>\n";

  x << "  <worldbody>\n";
  writeLightAndCamera(x, scene, cam_pose);
  writeFloorAndTable(x, scene, opt);
  writeBin(x, scene, opt);
  if (opt.arm.robot) {
    writeArm(x, opt, &built);
  } else {
    writeGripper(x, scene, opt);
  }
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    writeObject(x, scene.objects[static_cast<size_t>(i)], i, hull_vertices[static_cast<size_t>(i)],
                opt, &built);
  }
  if (opt.chessboard.enabled) writeChessboard(x, opt.chessboard);
  x << "  </worldbody>\n";

  writeEqualityAndActuators(x, opt);
  built.xml = x.str();
  return built;
}

}  // namespace tableclear::sim::detail
