// loadCalibration (OpenCV FileStorage YAML, stereo/stereo.hpp): the nesting check, then
// OpenCV's YAML parser and the keys. The input is written to a temporary .yaml file for each run
// (the reader takes a path). Property: an accepted calibration has finite intrinsics, a
// non-negative view count and positive image sizes.
#include <Eigen/Core>

#include "fuzz_common.hpp"
#include "tableclear/stereo/stereo.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  static fuzz::InputFile file("calibration.yaml");
  const std::string& path = file.write(data, size);
  stereo::StereoCalibration calibration;
  if (!fuzz::accepts([&] { calibration = stereo::loadCalibration(path); })) return 0;
  for (const stereo::CameraModel* camera : {&calibration.camera1, &calibration.camera2}) {
    fuzz::check(camera->K.allFinite() && camera->distortion.allFinite(),
                "an accepted camera with non-finite intrinsics");
    fuzz::check(camera->width > 0 && camera->height > 0, "an accepted camera without a size");
  }
  fuzz::check(calibration.R.allFinite() && calibration.T.allFinite(),
              "an accepted calibration with a non-finite R or T");
  fuzz::check(calibration.views >= 0, "an accepted calibration with negative views");
  return 0;
}
