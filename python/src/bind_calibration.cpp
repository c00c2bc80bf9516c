// Camera-to-robot (hand-eye) calibration for Python: images as NumPy arrays, tool poses as 4×4.

#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "convert.hpp"
#include "tableclear/calibration/hand_eye.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::python {
namespace {

/// H×W (grey) or H×W×3 (r, g, b) uint8.
stereo::Image imageFromArray(const py::handle& obj, std::size_t k) {
  const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || (a.ndim() != 2 && !(a.ndim() == 3 && a.shape(2) == 3)))
    throw InputError(ExitCode::kUsage,
                     "images[" + std::to_string(k) + "]: expected an H x W or H x W x 3 uint8 array");
  stereo::Image image;
  image.height = static_cast<int>(a.shape(0));
  image.width = static_cast<int>(a.shape(1));
  image.channels = a.ndim() == 3 ? 3 : 1;
  image.data.assign(a.data(), a.data() + a.size());
  return image;
}

}  // namespace

void bindCalibration(py::module_& m) {
  using calibration::HandEyeResult;
  py::class_<HandEyeResult>(m, "HandEyeResult",
                            "A hand-eye calibration: camera_pose (camera optical frame -> scene "
                            "frame, what perceive() and Frame take), board_to_gripper, the solver "
                            "kept and the consistency measures.")
      .def_property_readonly("camera_pose",
                             [](const HandEyeResult& r) { return poseToArray(r.camera_to_scene); })
      .def_property_readonly("board_to_gripper",
                             [](const HandEyeResult& r) { return poseToArray(r.board_to_gripper); })
      .def_property_readonly("method",
                             [](const HandEyeResult& r) { return calibration::handEyeMethodName(r.method); })
      .def_readonly("refined", &HandEyeResult::refined)
      .def_readonly("used", &HandEyeResult::used)
      .def_readonly("rejected", &HandEyeResult::rejected)
      .def_readonly("reprojection_rms_px", &HandEyeResult::reprojection_rms_px)
      .def_readonly("translation_rms_mm", &HandEyeResult::translation_rms_mm)
      .def_readonly("rotation_rms_deg", &HandEyeResult::rotation_rms_deg);

  m.def(
      "read_image",
      [](const std::string& path) {
        const stereo::Image image = stereo::readImage(path);
        py::array_t<std::uint8_t> out({image.height, image.width, image.channels});
        std::copy(image.data.begin(), image.data.end(), out.mutable_data());
        return out;
      },
      py::arg("path"), "Reads a PNG / JPEG as an H x W x 3 uint8 array (r, g, b).");

  m.def(
      "calibrate_hand_eye",
      [](const py::sequence& images, const py::sequence& tool_poses,
         const CameraIntrinsics& intrinsics, const std::vector<double>& distortion,
         const std::pair<int, int>& board, double square_m, const std::string& method,
         double max_reprojection_px) {
        if (distortion.size() != 5)
          throw InputError(ExitCode::kUsage, "distortion: expected 5 numbers (k1 k2 p1 p2 k3)");
        calibration::HandEyeOptions options;
        options.board = {board.first, board.second, square_m};
        options.method = calibration::handEyeMethodFromName(method);
        options.max_reprojection_px = max_reprojection_px;
        stereo::CameraModel camera;
        camera.width = intrinsics.width;
        camera.height = intrinsics.height;
        camera.K << intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0,
            1.0;
        for (int i = 0; i < 5; ++i) camera.distortion[i] = distortion[static_cast<std::size_t>(i)];
        std::vector<stereo::Image> imgs;
        for (std::size_t k = 0; k < images.size(); ++k) imgs.push_back(imageFromArray(images[k], k));
        std::vector<Pose> poses;
        for (std::size_t k = 0; k < tool_poses.size(); ++k)
          poses.push_back(poseFromArray(tool_poses[k], "tool_poses[" + std::to_string(k) + "]"));
        py::gil_scoped_release release;
        return calibration::calibrateHandEye(imgs, poses, camera, options);
      },
      py::arg("images"), py::arg("tool_poses"), py::arg("intrinsics"), py::kw_only(),
      py::arg("distortion") = std::vector<double>(5, 0.0), py::arg("board") = std::pair<int, int>{7, 6},
      py::arg("square_m") = 0.025, py::arg("method") = "auto", py::arg("max_reprojection_px") = 10.0,
      R"(Camera-to-robot calibration for a fixed camera and a chessboard held by the gripper
(`tableclear calibrate hand-eye`): images[k] (H x W or H x W x 3 uint8) taken while the robot
reported its gripper at tool_poses[k] (4 x 4, gripper -> scene/base frame). board: inner corners
(cols, rows), cols + rows odd; square_m: the square's side. Raises InvalidContent (33) for too few
views showing the board, degenerate rotations or images and poses that do not agree.)");
}

}  // namespace tableclear::python
