// Perception for Python: clouds from NumPy, depth frames, the options, perceive() and its
// objects (tableclear-objects/1).

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "convert.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/object_model.hpp"
#include "tableclear/core/objects_json.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::python {
namespace {

using perception::Cloud;

/// N×3 or H×W×3 points (any float dtype), optional uint8 colours of the same shape.
Cloud cloudFromArrays(const py::handle& points_obj, const py::handle& colors_obj) {
  const auto points =
      py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(points_obj);
  if (!points || (points.ndim() != 2 && points.ndim() != 3) ||
      points.shape(points.ndim() - 1) != 3)
    throw InputError(ExitCode::kUsage, "cloud: expected an N x 3 or H x W x 3 array of points");
  Cloud cloud;
  cloud.height = points.ndim() == 3 ? static_cast<int>(points.shape(0)) : 1;
  cloud.width = static_cast<int>(points.ndim() == 3 ? points.shape(1) : points.shape(0));
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  cloud.points.resize(n);
  // Eigen::Vector3f and std::array<uint8_t, 3> are packed triples: one copy each.
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  static_assert(sizeof(std::array<std::uint8_t, 3>) == 3);
  std::memcpy(static_cast<void*>(cloud.points.data()), points.data(), n * sizeof(Eigen::Vector3f));
  if (!colors_obj.is_none()) {
    const auto colors =
        py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(colors_obj);
    if (!colors || colors.ndim() != points.ndim() || colors.size() != points.size())
      throw InputError(ExitCode::kUsage,
                       "colors: expected a uint8 array of the points' shape (r, g, b per point)");
    cloud.rgb.resize(n);
    std::memcpy(static_cast<void*>(cloud.rgb.data()), colors.data(), 3 * n);
  }
  return cloud;
}

py::tuple cloudToArrays(const Cloud& cloud) {
  std::vector<py::ssize_t> shape;
  if (cloud.organised()) shape = {cloud.height, cloud.width, 3};
  else shape = {static_cast<py::ssize_t>(cloud.size()), 3};
  py::array_t<float> points(shape);
  float* p = points.mutable_data();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    for (int k = 0; k < 3; ++k) p[3 * i + static_cast<std::size_t>(k)] = cloud.points[i][k];
  if (cloud.rgb.empty()) return py::make_tuple(points, py::none());
  py::array_t<std::uint8_t> colors(shape);
  std::uint8_t* c = colors.mutable_data();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    for (int k = 0; k < 3; ++k) c[3 * i + static_cast<std::size_t>(k)] = cloud.rgb[i][k];
  return py::make_tuple(points, colors);
}

perception::FrameSource frameFromName(const std::string& name) {
  if (name == "scene") return perception::FrameSource::kScene;
  if (name == "camera") return perception::FrameSource::kCameraPose;
  if (name == "table") return perception::FrameSource::kTable;
  throw InputError(ExitCode::kUsage,
                   "frame: expected 'scene', 'camera' or 'table', got '" + name + "'");
}

/// What perceive() returns: the result and where it came from (for its document).
struct Perception {
  perception::PerceptionResult result;
  std::string source;
};

std::string objectsJson(const Perception& p) {
  ObjectsDocument doc;
  doc.source = p.source;
  doc.camera_to_scene = p.result.camera_to_scene;
  doc.table = p.result.table;
  doc.objects = p.result.objects;
  const perception::PerceptionTimings& t = p.result.timings;
  doc.timings = {t.filter_ms, t.table_ms, t.segment_ms, t.model_ms, t.total_ms};
  return objectsToJson(doc);
}

Perception perceiveArrays(const py::handle& points, const py::handle& camera_pose,
                          const py::handle& colors, const py::handle& frame,
                          const perception::PerceptionOptions& options, bool check,
                          const std::string& source) {
  Cloud cloud = cloudFromArrays(points, colors);
  perception::PerceptionInput input;
  input.frame = perception::FrameSource::kScene;
  if (!camera_pose.is_none()) {
    input.camera_to_scene = poseFromArray(camera_pose, "camera_pose");
    input.frame = perception::FrameSource::kCameraPose;
  }
  if (!frame.is_none()) input.frame = frameFromName(frame.cast<std::string>());
  if (input.frame == perception::FrameSource::kCameraPose && camera_pose.is_none())
    throw InputError(ExitCode::kUsage, "frame 'camera' needs camera_pose (a 4x4 camera_to_scene)");
  if (cloud.size() == 0) throw InputError(ExitCode::kInvalidContent, "the cloud has no points");
  options.validate();
  input.cloud = &cloud;
  Perception out;
  out.source = source;
  {
    py::gil_scoped_release release;
    out.result = perception::perceive(input, options);
  }
  if (check && out.result.status != perception::PerceptionStatus::kOk)
    throw InputError(ExitCode::kInvalidContent,
                     (source.empty() ? std::string("cloud") : source) + ": " + out.result.message);
  return out;
}

void bindOptions(py::module_& m) {
  using O = perception::PerceptionOptions;
  py::class_<O> o(m, "PerceptionOptions",
                  "Perception's options (perception/perceive.hpp; the keys of `perceive "
                  "--config`). PerceptionOptions(**fields) sets fields by name; validate() "
                  "raises UsageError naming the first bad one.");
  o.def(py::init<>());
  o.def(py::init([](const py::kwargs& kwargs) {
    O options;
    py::object dumps = py::module_::import("json").attr("dumps");
    for (const auto& [key, value] : kwargs) {
      py::object v = py::reinterpret_borrow<py::object>(value);
      if (py::isinstance<py::array>(v)) v = v.attr("tolist")();
      perception::setPerceptionOption(&options, key.cast<std::string>(),
                                      dumps(v).cast<std::string>());
    }
    return options;
  }));
  o.def("validate", &O::validate);
  o.def_static("names", &perception::perceptionOptionNames, "Every field's name.");
  o.def_static(
      "from_json",
      [](const std::string& text, const std::string& source) {
        return perception::perceptionOptionsFromJson(text, source);
      },
      py::arg("text"), py::arg("source") = "<json>",
      "Options from a JSON object of field names (as `perceive --config FILE`).");
#define TC_FIELD(name) o.def_readwrite(#name, &O::name)
  TC_FIELD(min_range_m);
  TC_FIELD(max_range_m);
  TC_FIELD(crop_min);
  TC_FIELD(crop_max);
  TC_FIELD(decimation);
  TC_FIELD(downsample_leaf_m);
  TC_FIELD(outlier_neighbours);
  TC_FIELD(outlier_stddev);
  TC_FIELD(plane_threshold_m);
  TC_FIELD(plane_max_iterations);
  TC_FIELD(plane_max_tilt_deg);
  TC_FIELD(plane_max_view_angle_deg);
  TC_FIELD(plane_max_tries);
  TC_FIELD(plane_min_inliers);
  TC_FIELD(prism_min_height_m);
  TC_FIELD(prism_max_height_m);
  TC_FIELD(voxel_resolution_m);
  TC_FIELD(seed_resolution_m);
  TC_FIELD(color_importance);
  TC_FIELD(spatial_importance);
  TC_FIELD(normal_importance);
  TC_FIELD(concavity_tolerance_deg);
  TC_FIELD(smoothness_threshold);
  TC_FIELD(min_segment_supervoxels);
  TC_FIELD(use_extended_convexity);
  TC_FIELD(use_sanity_criterion);
  TC_FIELD(color_split_width_m);
  TC_FIELD(color_split_distance);
  TC_FIELD(color_split_brightness);
  TC_FIELD(min_object_points);
  TC_FIELD(top_cell_m);
  TC_FIELD(min_object_width_m);
  TC_FIELD(merge_overlap_fraction);
  TC_FIELD(stack_tolerance_m);
  TC_FIELD(wall_max_width_m);
  TC_FIELD(wall_merge_gap_m);
  TC_FIELD(merge_stack_base);
  TC_FIELD(notch_split_width_m);
  TC_FIELD(notch_min_depth_m);
  TC_FIELD(table_edge_margin_m);
  TC_FIELD(image_border_px);
  TC_FIELD(image_border_fraction);
  TC_FIELD(verbose);
#undef TC_FIELD
}

void bindModels(py::module_& m) {
  py::class_<TablePlane>(m, "Table", "The table plane n·x + d = 0 (n up) and its outline.")
      .def_property_readonly("normal", [](const TablePlane& t) { return vector3ToArray(t.normal); })
      .def_readonly("d", &TablePlane::d)
      .def_property_readonly("outline",
                             [](const TablePlane& t) { return pointsToArray(t.outline); },
                             "the convex outline, N x 3, counter-clockwise seen from above");

  py::class_<ObjectModel>(m, "Object",
                          "One modelled object (thesis §4.4.1), scene frame; the fields of an "
                          "object of tableclear-objects/1.")
      .def_readonly("name", &ObjectModel::name)
      .def_property_readonly("centroid",
                             [](const ObjectModel& o) { return vector3ToArray(o.centroid); })
      .def_property_readonly("size", [](const ObjectModel& o) { return vector3ToArray(o.box.size); },
                             "full lengths of the oriented box along axis1, axis2, the normal")
      .def_property_readonly("points", [](const ObjectModel& o) { return o.top_points.size(); },
                             "number of top-surface points")
      .def_property_readonly("axis1", [](const ObjectModel& o) { return vector3ToArray(o.axis1); })
      .def_property_readonly("axis2", [](const ObjectModel& o) { return vector3ToArray(o.axis2); })
      .def_property_readonly(
          "box_center", [](const ObjectModel& o) { return vector3ToArray(o.box.pose.translation()); })
      .def_property_readonly("box_pose", [](const ObjectModel& o) { return poseToArray(o.box.pose); })
      .def_property_readonly("top_centroid",
                             [](const ObjectModel& o) { return vector3ToArray(o.top_centroid); })
      .def_property_readonly("top_points",
                             [](const ObjectModel& o) { return pointsToArray(o.top_points); })
      .def_property_readonly("footprint",
                             [](const ObjectModel& o) { return pointsToArray(o.footprint); })
      .def("__repr__", [](const ObjectModel& o) {
        return "<tableclear.Object " + o.name + " at (" + std::to_string(o.centroid.x()) + ", " +
               std::to_string(o.centroid.y()) + ", " + std::to_string(o.centroid.z()) + ")>";
      });
}

void bindFrames(py::module_& m) {
  py::class_<CameraIntrinsics>(m, "Intrinsics", "Pinhole intrinsics, pixels.")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy) {
             CameraIntrinsics k{width, height, fx, fy, cx, cy};
             k.validate();
             return k;
           }),
           py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"),
           py::arg("cy"))
      .def_readonly("width", &CameraIntrinsics::width)
      .def_readonly("height", &CameraIntrinsics::height)
      .def_readonly("fx", &CameraIntrinsics::fx)
      .def_readonly("fy", &CameraIntrinsics::fy)
      .def_readonly("cx", &CameraIntrinsics::cx)
      .def_readonly("cy", &CameraIntrinsics::cy);

  py::class_<DepthFrame>(m, "Frame",
                         "One organised depth image: depth (H x W, metres along the optical axis, "
                         "NaN or 0 = no return), the intrinsics, camera_pose (camera optical "
                         "frame -> scene, 4 x 4) and optional colour (H x W x 3 uint8).")
      .def(py::init([](const py::handle& depth_obj, const CameraIntrinsics& k,
                       const py::handle& camera_pose, const py::handle& rgb_obj) {
             const auto depth =
                 py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(depth_obj);
             if (!depth || depth.ndim() != 2 || depth.shape(0) != k.height ||
                 depth.shape(1) != k.width)
               throw InputError(ExitCode::kUsage,
                                "Frame: depth must be an H x W array matching the intrinsics (" +
                                    std::to_string(k.height) + " x " + std::to_string(k.width) +
                                    ")");
             DepthFrame f;
             f.intrinsics = k;
             f.camera_to_scene = poseFromArray(camera_pose, "camera_pose");
             f.depth_m.assign(depth.data(), depth.data() + depth.size());
             for (float& z : f.depth_m) {
               if (!(z > 0.0f) || !std::isfinite(z)) z = std::nanf("");
             }
             if (!rgb_obj.is_none()) {
               const auto rgb =
                   py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(
                       rgb_obj);
               if (!rgb || rgb.ndim() != 3 || rgb.shape(0) != k.height ||
                   rgb.shape(1) != k.width || rgb.shape(2) != 3)
                 throw InputError(ExitCode::kUsage, "Frame: rgb must be H x W x 3 uint8");
               f.rgb.assign(rgb.data(), rgb.data() + rgb.size());
             }
             return f;
           }),
           py::arg("depth"), py::arg("intrinsics"), py::arg("camera_pose"),
           py::arg("rgb") = py::none())
      .def_readonly("intrinsics", &DepthFrame::intrinsics)
      .def_property_readonly("camera_pose",
                             [](const DepthFrame& f) { return poseToArray(f.camera_to_scene); })
      .def_property_readonly("depth",
                             [](const DepthFrame& f) {
                               py::array_t<float> out({f.intrinsics.height, f.intrinsics.width});
                               std::copy(f.depth_m.begin(), f.depth_m.end(), out.mutable_data());
                               return out;
                             })
      .def_property_readonly("rgb",
                             [](const DepthFrame& f) -> py::object {
                               if (f.rgb.empty()) return py::none();
                               py::array_t<std::uint8_t> out(
                                   {f.intrinsics.height, f.intrinsics.width, 3});
                               std::copy(f.rgb.begin(), f.rgb.end(), out.mutable_data());
                               return out;
                             })
      .def(
          "points",
          [](const DepthFrame& f) -> py::object {
            const py::tuple arrays = cloudToArrays(perception::cloudFromDepthFrame(f));
            return arrays[0];
          },
          "H x W x 3 points in the camera optical frame (NaN where no return)");
}

}  // namespace

void bindPerception(py::module_& m) {
  bindOptions(m);
  bindModels(m);
  bindFrames(m);

  py::class_<Perception>(m, "Perception", "What perceive() found.")
      .def_property_readonly(
          "status", [](const Perception& p) { return perception::perceptionStatusName(p.result.status); })
      .def_property_readonly(
          "ok", [](const Perception& p) { return p.result.status == perception::PerceptionStatus::kOk; })
      .def_property_readonly("message", [](const Perception& p) { return p.result.message; })
      .def_property_readonly("table", [](const Perception& p) { return p.result.table; })
      .def_property_readonly("objects", [](const Perception& p) { return p.result.objects; })
      .def_property_readonly("camera_pose",
                             [](const Perception& p) { return poseToArray(p.result.camera_to_scene); })
      .def_property_readonly("timings_ms",
                             [](const Perception& p) {
                               const auto& t = p.result.timings;
                               py::dict d;
                               d["filter"] = t.filter_ms;
                               d["table"] = t.table_ms;
                               d["segment"] = t.segment_ms;
                               d["model"] = t.model_ms;
                               d["total"] = t.total_ms;
                               return d;
                             })
      .def("to_json", &objectsJson,
           "The tableclear-objects/1 document, as `tableclear perceive --json` writes it.");

  m.def(
      "perceive",
      [](const py::handle& points, const py::handle& camera_pose, const py::handle& colors,
         const py::handle& frame, const std::optional<perception::PerceptionOptions>& options,
         bool check, const std::string& source) {
        return perceiveArrays(points, camera_pose, colors, frame,
                              options ? *options : perception::PerceptionOptions{}, check, source);
      },
      py::arg("cloud"), py::arg("camera_pose") = py::none(), py::kw_only(),
      py::arg("colors") = py::none(), py::arg("frame") = py::none(),
      py::arg("options") = py::none(), py::arg("check") = true, py::arg("source") = "",
      R"(Table plane and object models from one cloud (perception/perceive.hpp).

cloud: N x 3 or H x W x 3 float array (metres; NaN = no return). camera_pose: 4 x 4
camera_to_scene; given, the cloud is in the camera frame. frame: 'scene' (default without
camera_pose: the cloud is in the scene frame), 'camera' (default with it), or 'table' (camera
frame; the table found defines the scene frame). colors: uint8, the points' shape.
check: raise InvalidContent (exit code 33, as `tableclear perceive`) when no table is found;
False returns the Perception with its status. The GIL is released while it runs.)");

  m.def(
      "read_cloud",
      [](const std::string& path) { return cloudToArrays(perception::readCloud(path)); },
      py::arg("path"),
      "Reads a PCD or PLY file: (points, colors), H x W x 3 when organised, else N x 3; colors "
      "None without colour.");

  m.def(
      "_perceive_cpp_ms",
      [](const py::handle& points, const py::handle& colors, const std::string& frame,
         const py::handle& camera_pose, int repeats) {
        // The C++ call alone, on a cloud converted once: what perceive() through Python is
        // compared with (scripts/python_overhead.py).
        Cloud cloud = cloudFromArrays(points, colors);
        perception::PerceptionInput input;
        input.cloud = &cloud;
        input.frame = frameFromName(frame);
        if (!camera_pose.is_none()) input.camera_to_scene = poseFromArray(camera_pose, "camera_pose");
        std::vector<double> ms;
        py::gil_scoped_release release;
        for (int i = 0; i < repeats; ++i) {
          const auto t0 = std::chrono::steady_clock::now();
          const perception::PerceptionResult r = perception::perceive(input);
          ms.push_back(std::chrono::duration<double, std::milli>(
                           std::chrono::steady_clock::now() - t0)
                           .count());
        }
        return ms;
      },
      py::arg("cloud"), py::arg("colors"), py::arg("frame"), py::arg("camera_pose"),
      py::arg("repeats") = 5);
}

}  // namespace tableclear::python
