#include "tableclear/kinematics/robot_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#if __has_include(<tinyxml.h>)
#include <tinyxml.h>
#define TABLECLEAR_HAVE_TINYXML 1
#endif

#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"

namespace tableclear {
namespace detail {
extern const char* const kWam7UrdfText;  // generated from data/robots/wam7.urdf
}  // namespace detail

namespace kinematics {
namespace {

constexpr const char* kWamSource = "<embedded wam7.urdf>";

[[noreturn]] void fail(ExitCode code, const std::string& source, const std::string& what) {
  throw InputError(code, source + ": " + what);
}

bool isRigid(const Pose& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  return pose.matrix().allFinite() &&
         (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
         r.determinant() > 0.0;
}

void requireRigid(const Pose& pose, const char* what) {
  if (!isRigid(pose)) {
    std::ostringstream text;
    text << "RobotModel: " << what << " must be a rigid transform (orthonormal rotation, finite), "
         << "got\n"
         << pose.matrix();
    throw InvalidArgument(text.str());
  }
}

Pose toPose(const urdf::Pose& p) {
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  pose.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                      .normalized()
                      .toRotationMatrix();
  return pose;
}

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

/// urdfdom reports why it rejected a file only through console_bridge's log. This collects
/// those lines while one parse runs (and keeps them off stderr); the mutex serialises parses
/// because console_bridge's handler is process-global.
class LogCapture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

/// Elements nested deeper than this are refused before TinyXML parses (it recurses once per level:
/// 100k levels overflow the stack). A URDF is 3 deep (robot/link/collision/geometry/box: 5).
constexpr int kMaxXmlDepth = 64;
/// A URDF larger than this is refused before it is parsed (the WAM's is 20 kB).
constexpr std::size_t kMaxUrdfBytes = 16u << 20;

/// Deepest element nesting of `xml`, from a scan of its tags (comments, CDATA, <?…?> and <!…>
/// skipped, '>' inside quoted attribute values ignored); stops counting past kMaxXmlDepth.
int xmlDepth(const std::string& xml) {
  int depth = 0;
  int deepest = 0;
  std::size_t i = 0;
  const auto skipPast = [&](const char* end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string::npos ? xml.size() : at + std::char_traits<char>::length(end);
  };
  while ((i = xml.find('<', i)) != std::string::npos && deepest <= kMaxXmlDepth) {
    if (xml.compare(i, 4, "<!--") == 0) {
      skipPast("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skipPast("]]>");
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      skipPast(">");
    } else {
      const bool closing = xml.compare(i, 2, "</") == 0;
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size() && (quote != 0 || xml[j] != '>'); ++j) {
        if (quote == 0 && (xml[j] == '"' || xml[j] == '\'')) {
          quote = xml[j];
        } else if (quote != 0 && xml[j] == quote) {
          quote = 0;
        }
      }
      const bool empty = j < xml.size() && xml[j - 1] == '/';
      if (closing) {
        --depth;
      } else if (!empty) {
        deepest = std::max(deepest, ++depth);
      }
      i = j;
    }
  }
  return deepest;
}

/// Length of the well-formed UTF-8 sequence at `text[i]` (1-4), or 0 if none starts there: no
/// overlong forms, no surrogates, nothing above U+10FFFF, no sequence cut short by the end.
std::size_t utf8SequenceLength(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) {
    return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u;
  };
  const unsigned lead = byte(0);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned second_lo = 0x80;
  unsigned second_hi = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) second_lo = 0xA0;  // overlong
    if (lead == 0xED) second_hi = 0x9F;  // surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) second_lo = 0x90;  // overlong
    if (lead == 0xF4) second_hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (byte(1) < second_lo || byte(1) > second_hi) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
  }
  return length;
}

/// "source:LINE: byte I", for a message about the byte at `i` of `xml`.
std::string atByte(const std::string& xml, const std::string& source, std::size_t i) {
  const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(i), '\n');
  return source + ":" + std::to_string(line) + ": byte " + std::to_string(i);
}

/// A URDF is XML text: UTF-8, and no control characters but tab, line feed and carriage return
/// (XML 1.0's Char). Checked before TinyXML sees it: TinyXML 2.6.2's GetChar steps over the
/// terminating NUL when the input ends inside a multi-byte sequence and then reads past the buffer
/// (heap overflow found by fuzz/fuzz_urdf.cpp:
/// fuzz/regressions/urdf/utf8_lead_byte_at_the_end.urdf).
void requireXmlText(const std::string& xml, const std::string& source) {
  for (std::size_t i = 0; i < xml.size();) {
    const auto u = static_cast<unsigned char>(xml[i]);
    const bool control = u < 0x20 && u != '\t' && u != '\n' && u != '\r';
    const std::size_t length = control ? 0 : utf8SequenceLength(xml, i);
    if (length == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(u));
      throw InputError(
          ExitCode::kMalformedFile,
          atByte(xml, source, i) + " (" + hex + ") is " +
              (control ? "a control character" : "not part of a well-formed UTF-8 sequence") +
              "; a URDF is UTF-8 XML text");
    }
    i += length;
  }
}

/// No '%' outside comments. urdfdom 3.0 hands names, attribute values and the text of its own
/// exceptions to console_bridge as the printf *format* (`CONSOLE_BRIDGE_logError(e.what())` in
/// pose.cpp, link.cpp, model.cpp), so `xyz="0 %n 0"` makes it write through a garbage pointer
/// (SEGV under ASan; glibc's fortify aborts on `%n`; a `%s` would read through a garbage
/// pointer) — found by
/// fuzz/fuzz_urdf.cpp: fuzz/regressions/urdf/percent_n_in_an_origin.urdf. Comments never reach
/// urdfdom's messages, so '%' stays allowed there.
void requireNoPercentOutsideComments(const std::string& xml, const std::string& source) {
  for (std::size_t i = 0; (i = xml.find_first_of("<%", i)) != std::string::npos;) {
    if (xml[i] == '<') {
      i = xml.compare(i, 4, "<!--") == 0 ? xml.find("-->", i + 4) : i + 1;
      if (i == std::string::npos) return;  // an unterminated comment: TinyXML refuses it
      continue;
    }
    throw InputError(ExitCode::kMalformedFile,
                     atByte(xml, source, i) +
                         " is '%': urdfdom passes names and values to printf as its format, "
                         "where a '%' can crash it; a URDF may have '%' in comments only");
  }
}

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& xml, const std::string& source) {
  if (xml.size() > kMaxUrdfBytes) {
    fail(ExitCode::kMalformedFile, source,
         std::to_string(xml.size()) + " bytes; a URDF may have at most " +
             std::to_string(kMaxUrdfBytes) + " bytes");
  }
  requireXmlText(xml, source);
  requireNoPercentOutsideComments(xml, source);
  if (xmlDepth(xml) > kMaxXmlDepth) {
    fail(ExitCode::kMalformedFile, source,
         "XML elements nested more than " + std::to_string(kMaxXmlDepth) + " deep");
  }
#ifdef TABLECLEAR_HAVE_TINYXML
  // Check well-formedness ourselves first: urdfdom would only say "failed", without the line.
  {
    TiXmlDocument document;
    document.Parse(xml.c_str());
    if (document.Error()) {
      // TinyXML gives no position for errors at the end of the input (row 0).
      const std::string where = document.ErrorRow() > 0
                                    ? " at line " + std::to_string(document.ErrorRow()) +
                                          ", column " + std::to_string(document.ErrorCol())
                                    : "";
      fail(ExitCode::kMalformedFile, source,
           "not well-formed XML" + where + ": " + document.ErrorDesc());
    }
  }
#endif
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  LogCapture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    fail(ExitCode::kInvalidContent, source,
         "not a valid URDF: " +
             (capture.text().empty() ? std::string("urdfdom refused it") : capture.text()));
  }
  return model;
}

std::string linkNames(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::string names;
  const std::size_t shown = std::min<std::size_t>(links.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) names += (i ? ", " : "") + links[i]->name;
  if (links.size() > shown) names += ", …";
  return names;
}

}  // namespace

RobotModel RobotModel::fromUrdfFile(const std::string& path, const std::string& base_link,
                                    const std::string& tip_link, const Pose& tool,
                                    const Pose& mount) {
  return fromUrdfString(readTextFile(path), path, base_link, tip_link, tool, mount);
}

namespace {

/// The <collision> primitives of `link`, their origins moved by `offset` (the link's pose in
/// the frame it moves with). A link with none, or with a mesh, is noted in `missing`.
void readCollision(const urdf::Link& link, const Pose& offset, int frame,
                   std::vector<LinkGeometry>* geometry, std::vector<std::string>* missing,
                   bool tool = false) {
  LinkGeometry g;
  g.link = link.name;
  g.frame = frame;
  bool mesh = false;
  for (const urdf::CollisionSharedPtr& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    CollisionShape shape;
    shape.origin = offset * toPose(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*c->geometry);
        shape.type = CollisionShape::Type::kSphere;
        shape.size = Eigen::Vector3d(sphere.radius, 0.0, 0.0);
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*c->geometry);
        shape.type = CollisionShape::Type::kBox;
        shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*c->geometry);
        shape.type = CollisionShape::Type::kCylinder;
        shape.size = Eigen::Vector3d(cylinder.radius, 0.0, cylinder.length);
        break;
      }
      default:
        mesh = true;
        continue;
    }
    g.shapes.push_back(shape);
  }
  if (link.inertial && link.inertial->mass > 0.0) {
    const urdf::Inertial& in = *link.inertial;
    g.has_inertial = true;
    g.inertial.mass_kg = in.mass;
    g.inertial.origin = offset * toPose(in.origin);
    g.inertial.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  }
  if (tool && g.shapes.empty()) return;  // a frame-only link below the tip: nothing to check
  g.tool = tool;
  if (g.shapes.empty()) {
    missing->push_back(
        "'" + link.name + "' (" +
        (mesh ? "mesh collision: use box, cylinder or sphere" : "no <collision> element") + ")");
  }
  geometry->push_back(std::move(g));
}

/// The tool links: every link below `link` reached through fixed joints only, depth first,
/// `offset` being `link`'s pose in the frame it moves with (joint `frame`'s).
void readToolLinks(const urdf::ModelInterface& urdf_model, const urdf::Link& link,
                   const Pose& offset, int frame, int depth, std::vector<LinkGeometry>* geometry,
                   std::vector<std::string>* missing) {
  if (depth > 64) return;  // a tool is a handful of links; deeper is a malformed tree
  for (const urdf::JointSharedPtr& joint : link.child_joints) {
    if (!joint || joint->type != urdf::Joint::FIXED) continue;
    const urdf::LinkConstSharedPtr child = urdf_model.getLink(joint->child_link_name);
    if (!child) continue;
    const Pose origin = offset * toPose(joint->parent_to_joint_origin_transform);
    readCollision(*child, origin, frame, geometry, missing, true);
    readToolLinks(urdf_model, *child, origin, frame, depth + 1, geometry, missing);
  }
}

/// The joints from tip link up to base link, tip first: both links must exist, and the tip
/// descend from the base. urdfdom accepts a joint whose parent is its own child (a cycle): the
/// walk stops at a link met twice, which otherwise loops until memory runs out (found by
/// fuzz/fuzz_urdf.cpp).
std::vector<urdf::JointConstSharedPtr> jointsAboveTip(const urdf::ModelInterface& urdf_model,
                                                      const std::string& base_link,
                                                      const std::string& tip_link,
                                                      const std::string& source) {
  for (const auto* name : {&base_link, &tip_link}) {
    if (!urdf_model.getLink(*name)) {
      fail(ExitCode::kInvalidContent, source,
           "no link named '" + *name + "' (" + (name == &base_link ? "base" : "tip") +
               " link); links are: " + linkNames(urdf_model));
    }
  }
  // Walk up from the tip; the base must be met on the way.
  std::vector<urdf::JointConstSharedPtr> chain;
  std::set<std::string> walked;
  for (urdf::LinkConstSharedPtr link = urdf_model.getLink(tip_link); link->name != base_link;) {
    if (!walked.insert(link->name).second) {
      fail(ExitCode::kInvalidContent, source,
           "the joints above tip link '" + tip_link + "' make a cycle (through link '" +
               link->name + "')");
    }
    if (!link->parent_joint) {
      fail(ExitCode::kInvalidContent, source,
           "no chain from base link '" + base_link + "' to tip link '" + tip_link + "': '" +
               tip_link + "' does not descend from '" + base_link + "'");
    }
    chain.push_back(link->parent_joint);
    link = urdf_model.getLink(link->parent_joint->parent_link_name);
  }
  return chain;
}

/// A movable joint's limits and axis, as the chain's joints need them.
struct MovableJoint {
  double lower;
  double upper;
  Eigen::Vector3d axis;  // not normalised
};

/// Checks a non-fixed joint of the chain: revolute, no mimic, finite limits lower < upper, a
/// non-zero axis; fails naming the joint otherwise.
MovableJoint checkMovableJoint(const urdf::Joint& joint, const std::string& source) {
  const std::string where = "joint '" + joint.name + "'";
  if (joint.type != urdf::Joint::REVOLUTE) {
    fail(ExitCode::kInvalidContent, source,
         where + " is " + jointTypeName(joint.type) +
             ": only revolute (and fixed) joints are supported in the chain" +
             (joint.type == urdf::Joint::CONTINUOUS
                  ? " (IK needs finite limits: declare it revolute with <limit lower upper>)"
                  : ""));
  }
  if (joint.mimic) {
    fail(ExitCode::kInvalidContent, source,
         where + " mimics '" + joint.mimic->joint_name + "': mimic joints are not supported");
  }
  if (!joint.limits) {
    fail(ExitCode::kInvalidContent, source, where + " has no <limit>");
  }
  const double lower = joint.limits->lower;
  const double upper = joint.limits->upper;
  if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower < upper)) {
    fail(ExitCode::kInvalidContent, source,
         where + " has limits [" + std::to_string(lower) + ", " + std::to_string(upper) +
             "]: need finite lower < upper (are <limit lower=… upper=…> missing?)");
  }
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!axis.allFinite() || axis.norm() < 1e-9) {
    fail(ExitCode::kInvalidContent, source, where + " has a zero <axis>");
  }
  return {lower, upper, axis};
}

}  // namespace

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source,
                                      const std::string& base_link, const std::string& tip_link,
                                      const Pose& tool, const Pose& mount) {
  requireRigid(tool, "tool");
  requireRigid(mount, "mount");
  const urdf::ModelInterfaceSharedPtr urdf_model = parseUrdf(xml, source);
  const std::vector<urdf::JointConstSharedPtr> chain =
      jointsAboveTip(*urdf_model, base_link, tip_link, source);

  RobotModel model;
  model.source_ = source;
  model.base_link_ = base_link;
  model.tip_link_ = tip_link;
  model.tool_ = tool;
  model.mount_ = mount;
  Pose pending = Pose::Identity();  // fixed joints since the last movable one
  readCollision(*urdf_model->getLink(base_link), Pose::Identity(), -1, &model.link_geometry_,
                &model.links_without_collision_);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const urdf::Joint& joint = **it;
    const Pose origin = pending * toPose(joint.parent_to_joint_origin_transform);
    const urdf::Link& child = *urdf_model->getLink(joint.child_link_name);
    if (joint.type == urdf::Joint::FIXED) {
      pending = origin;
      // A fixed child moves with the last movable joint's frame (or the base's).
      readCollision(child, origin, static_cast<int>(model.joints_.size()) - 1,
                    &model.link_geometry_, &model.links_without_collision_);
      continue;
    }
    const MovableJoint movable = checkMovableJoint(joint, source);
    if (static_cast<int>(model.joints_.size()) == kMaxDof) {
      fail(ExitCode::kInvalidContent, source,
           "the chain from '" + base_link + "' to '" + tip_link + "' has more than " +
               std::to_string(kMaxDof) + " revolute joints");
    }
    model.joints_.push_back({joint.name,
                             origin,
                             movable.axis.normalized(),
                             {movable.lower, movable.upper},
                             std::max(0.0, joint.limits->effort),
                             std::max(0.0, joint.limits->velocity)});
    pending = Pose::Identity();
    readCollision(child, Pose::Identity(), static_cast<int>(model.joints_.size()) - 1,
                  &model.link_geometry_, &model.links_without_collision_);
  }
  if (model.joints_.empty()) {
    fail(ExitCode::kInvalidContent, source,
         "the chain from '" + base_link + "' to '" + tip_link + "' has no revolute joint");
  }
  model.tip_offset_ = pending;
  readToolLinks(*urdf_model, *urdf_model->getLink(tip_link), pending,
                static_cast<int>(model.joints_.size()) - 1, 0, &model.link_geometry_,
                &model.links_without_collision_);
  model.finish();
  model.home_.resize(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.limits_[static_cast<std::size_t>(i)];
    model.home_[i] = (l.lower <= 0.0 && 0.0 <= l.upper) ? 0.0 : 0.5 * (l.lower + l.upper);
  }
  return model;
}

const char* RobotModel::wamUrdfText() { return ::tableclear::detail::kWam7UrdfText; }

Eigen::VectorXd RobotModel::wamHome() {
  Eigen::VectorXd home(7);
  home << 0.0, -1.9, 0.0, 2.9, 0.0, 0.0, 0.0;
  return home;
}

RobotModel RobotModel::barrettWam(const Pose& mount) {
  // Parsing the embedded text once per process keeps barrettWam() cheap to call anywhere.
  static const RobotModel wam = [] {
    Pose tool = Pose::Identity();
    tool.translation().z() = kWamTcpOffsetM;
    return fromUrdfString(::tableclear::detail::kWam7UrdfText, kWamSource, "wam_base",
                          "wam_tool_plate", tool)
        .withHome(wamHome());
  }();
  return wam.withMount(mount);
}

RobotModel RobotModel::withMount(const Pose& mount) const {
  requireRigid(mount, "mount");
  RobotModel copy = *this;
  copy.mount_ = mount;
  return copy;
}

RobotModel RobotModel::withHome(const Eigen::VectorXd& home) const {
  if (!withinLimits(home)) {
    std::ostringstream text;
    text << "RobotModel::withHome: home (" << home.transpose() << ") must have " << dof()
         << " finite entries within the joint limits";
    throw InvalidArgument(text.str());
  }
  RobotModel copy = *this;
  copy.home_ = home;
  return copy;
}

bool RobotModel::withinLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    const JointLimits& l = limits_[static_cast<std::size_t>(i)];
    if (!(l.lower <= q[i] && q[i] <= l.upper)) return false;  // also false for NaN
  }
  return true;
}

void RobotModel::requireCollisionGeometry() const {
  if (links_without_collision_.empty()) return;
  std::string names;
  for (const std::string& l : links_without_collision_) names += (names.empty() ? "" : ", ") + l;
  fail(ExitCode::kInvalidContent, source_,
       "links of the chain '" + base_link_ + "' -> '" + tip_link_ +
           "' without a collision shape, needed to check the arm for collisions: " + names);
}

void RobotModel::jointFrames(const Eigen::Ref<const Eigen::VectorXd>& q,
                             std::vector<Pose>* frames) const {
  assert(q.size() == dof());
  frames->resize(joints_.size() + 1);
  (*frames)[0] = mount_;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const ChainJoint& j = joints_[k];
    (*frames)[k + 1] =
        (*frames)[k] * j.origin * Eigen::AngleAxisd(q[static_cast<Eigen::Index>(k)], j.axis);
  }
}

void RobotModel::collisionPoses(const Eigen::Ref<const Eigen::VectorXd>& q,
                                std::vector<Pose>* out) const {
  // frames[k + 1]: the scene-frame pose of joint k's rotated frame; frames[0]: the mount.
  std::vector<Pose> frames;
  jointFrames(q, &frames);
  out->clear();
  for (const LinkGeometry& g : link_geometry_) {
    for (const CollisionShape& shape : g.shapes) {
      out->push_back(frames[static_cast<std::size_t>(g.frame + 1)] * shape.origin);
    }
  }
}

void RobotModel::finish() {
  limits_.clear();
  for (const ChainJoint& joint : joints_) limits_.push_back(joint.limits);
  tip_to_tcp_ = tip_offset_ * tool_;

  // Reach bound. The TCP is the shoulder plus the link vectors t_1 … t_n (t_i: the origin of
  // joint i+1, or the TCP for i = n, in joint i's rotated frame), each turned by the joints
  // before it, so |TCP − shoulder| ≤ Σ|t_i|. A link vector that lies along the axes of all the
  // joints back to the start of the previous link cannot be swung relative to it, so the two are
  // one rigid link and are measured together (|t_a + R t_b| ≤ |t_a| + |t_b|): for the WAM that
  // folds the 0.045 m elbow offset into the forearm.
  const int n = dof();
  auto link = [&](int i) -> const Eigen::Vector3d {  // t_i, 0-based
    return i + 1 < n ? joints_[static_cast<std::size_t>(i + 1)].origin.translation()
                     : tip_to_tcp_.translation();
  };
  double reach = 0.0;
  int start = 0;  // the current rigid link begins in joint `start`'s rotated frame
  Eigen::Vector3d group = link(0);
  for (int k = 1; k < n; ++k) {
    Eigen::Vector3d v = link(k);
    bool rigid = true;
    for (int j = k; j > start && rigid; --j) {
      const ChainJoint& joint = joints_[static_cast<std::size_t>(j)];
      rigid = v.cross(joint.axis).norm() <= 1e-12 * (1.0 + v.norm());
      v = joint.origin.linear() * v;
    }
    if (rigid) {
      group += v;
    } else {
      reach += group.norm();
      start = k;
      group = link(k);
    }
  }
  reach += group.norm();
  reach_radius_m_ = reach;
}

}  // namespace kinematics
}  // namespace tableclear
