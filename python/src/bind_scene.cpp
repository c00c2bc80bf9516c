// Scenes (tableclear-scene/1), the virtual depth camera and robots for Python.

#include <algorithm>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "convert.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/kinematics/robot_model.hpp"
#include "tableclear/pipeline/experiment.hpp"

namespace tableclear::python {
namespace {

SceneObject& objectNamed(Scene& scene, const std::string& name) {
  for (SceneObject& o : scene.objects) {
    if (o.name == name) return o;
  }
  throw py::key_error("the scene has no object '" + name + "'");
}

void bindSceneClass(py::module_& m) {
  py::class_<SceneObject>(m, "SceneObject", "One object of a scene (ground truth).")
      .def_readonly("name", &SceneObject::name)
      .def_property_readonly("shape",
                             [](const SceneObject& o) { return shapeTypeName(o.shape); })
      .def_property_readonly("size", [](const SceneObject& o) { return vector3ToArray(o.size); })
      .def_readonly("radius", &SceneObject::radius)
      .def_readonly("length", &SceneObject::length)
      .def_property_readonly("pose", [](const SceneObject& o) { return poseToArray(o.pose); })
      .def_property_readonly("xyz",
                             [](const SceneObject& o) { return vector3ToArray(o.pose.translation()); });

  py::class_<Scene>(m, "Scene", "A tableclear-scene/1 scene: table, camera, robot, bin, objects.")
      .def_readonly("name", &Scene::name)
      .def_property_readonly("objects", [](const Scene& s) { return s.objects; })
      .def_property_readonly("object_names",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const auto& o : s.objects) names.push_back(o.name);
                               return names;
                             })
      .def_property_readonly("camera_pose",
                             [](const Scene& s) { return poseToArray(cameraPose(s.camera)); },
                             "the scene camera's optical frame in the scene frame")
      .def_property_readonly("intrinsics",
                             [](const Scene& s) {
                               return CameraIntrinsics::fromFovy(s.camera.width, s.camera.height,
                                                                 s.camera.fovy_deg);
                             })
      .def(
          "remove",
          [](Scene& s, const std::string& name) {
            objectNamed(s, name);
            s.objects.erase(std::remove_if(s.objects.begin(), s.objects.end(),
                                           [&](const SceneObject& o) { return o.name == name; }),
                            s.objects.end());
          },
          py::arg("name"), "Removes an object (raises KeyError for an unknown name).")
      .def(
          "move",
          [](Scene& s, const std::string& name, const Eigen::Vector3d& delta) {
            SceneObject& o = objectNamed(s, name);
            o.pose.translation() += delta;
          },
          py::arg("name"), py::arg("delta"), "Translates an object by delta (x, y, z), metres.")
      .def("copy", [](const Scene& s) { return s; })
      .def("to_json", &sceneToJson, "The scene as a tableclear-scene/1 document.")
      .def("__repr__", [](const Scene& s) {
        return "<tableclear.Scene '" + s.name + "' with " + std::to_string(s.objects.size()) +
               " objects>";
      });

  m.def(
      "load_scene",
      [](const std::optional<std::string>& path) {
        return path ? readScene(*path) : defaultScene();
      },
      py::arg("path") = py::none(),
      "Reads a tableclear-scene/1 file (None: the embedded default 7-object scene). Raises "
      "FileNotFound (31), MalformedFile (32) or InvalidContent (33) as `tableclear` does.");
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source) {
        return parseScene(text, source);
      },
      py::arg("text"), py::arg("source") = "<string>", "A scene from its JSON text.");
  m.def(
      "random_scene", [](int count, std::uint32_t seed) { return randomClutteredScene(count, seed); },
      py::arg("count"), py::arg("seed") = 1,
      "A seeded random cluttered scene of `count` objects (`tableclear state --random`).");
  m.def(
      "render_depth",
      [](const Scene& scene, std::uint32_t seed, bool noise, bool colour) {
        DepthNoiseOptions n;
        n.enabled = noise;
        n.seed = seed;
        RenderColourOptions c;
        c.enabled = colour;
        py::gil_scoped_release release;
        return renderDepth(scene, n, c);
      },
      py::arg("scene"), py::kw_only(), py::arg("seed") = 1, py::arg("noise") = true,
      py::arg("colour") = true,
      "What the scene's camera sees (the ray-casting virtual RGB-D camera, Kinect-like noise "
      "seeded by `seed`): a Frame.");
}

void bindRobot(py::module_& m) {
  using kinematics::RobotModel;
  py::class_<RobotModel, std::shared_ptr<RobotModel>>(
      m, "Robot", "An arm: a revolute chain with joint limits, a TCP and a mount (scene frame).")
      .def_static(
          "wam",
          [](const std::optional<Scene>& scene) {
            return std::make_shared<RobotModel>(pipeline::sceneRobot(scene ? *scene : Scene{}));
          },
          py::arg("scene") = py::none(),
          "The embedded 7-DoF Barrett WAM with its gripper, mounted where the scene says "
          "(None: at the scene origin).")
      .def_static(
          "from_urdf",
          [](const std::string& path, const std::string& base_link, const std::string& tip_link,
             const py::handle& tool, const py::handle& mount) {
            const Pose t = tool.is_none() ? Pose::Identity() : poseFromArray(tool, "tool");
            const Pose mo = mount.is_none() ? Pose::Identity() : poseFromArray(mount, "mount");
            return std::make_shared<RobotModel>(
                RobotModel::fromUrdfFile(path, base_link, tip_link, t, mo));
          },
          py::arg("path"), py::arg("base_link"), py::arg("tip_link"), py::kw_only(),
          py::arg("tool") = py::none(), py::arg("mount") = py::none(),
          "Any revolute chain of a URDF. tool: the TCP in the tip link (4 x 4; its +z the "
          "approach, +y the closing direction); mount: the base in the scene frame.")
      .def_property_readonly("dof", &RobotModel::dof)
      .def_property_readonly("source", &RobotModel::source)
      .def_property_readonly("home", [](const RobotModel& r) { return vectorToArray(r.home()); })
      .def_property_readonly("mount", [](const RobotModel& r) { return poseToArray(r.mount()); })
      .def(
          "forward",
          [](const RobotModel& r, const Eigen::VectorXd& q) {
            if (q.size() != r.dof())
              throw InputError(ExitCode::kUsage,
                               "forward: expected " + std::to_string(r.dof()) + " joint values");
            kinematics::IkWorkspace workspace(r);
            return poseToArray(kinematics::forwardKinematics(r, q, workspace));
          },
          py::arg("q"), "The TCP (gripper frame) in the scene frame at joint values q.");
}

}  // namespace

void bindScene(py::module_& m) {
  bindSceneClass(m);
  bindRobot(m);
}

}  // namespace tableclear::python
