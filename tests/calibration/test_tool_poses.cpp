// calibration::parseToolPoses (tool_poses.hpp): both pose forms, the bare list, image names by
// file name, and every refusal with its exit code and the key it names.

#include <gtest/gtest.h>

#include <string>

#include <Eigen/Geometry>

#include "tableclear/calibration/tool_poses.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::calibration {
namespace {

/// The InputError that parsing `text` throws (fails the test when there is none).
InputError refusalOf(const std::string& text) {
  try {
    parseToolPoses(text, "poses.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return InputError(ExitCode::kOk, "");
}

TEST(ToolPoses, ReadsBothFormsByFileName) {
  const auto poses = parseToolPoses(R"({"format": "tableclear-tool-poses/1", "poses": [
      {"image": "view_00.png", "xyz": [0.5, -0.1, 0.3], "quaternion_xyzw": [0, 0, 2, 2]},
      {"image": "some/dir/view_01.png",
       "matrix": [[0, -1, 0, 0.4], [1, 0, 0, 0.2], [0, 0, 1, 0.1], [0, 0, 0, 1]]}]})",
                                    "poses.json");
  ASSERT_EQ(poses.size(), 2u);
  const Pose& a = poses.at("view_00.png");
  EXPECT_TRUE(a.translation().isApprox(Eigen::Vector3d(0.5, -0.1, 0.3)));
  // [0, 0, 2, 2] normalised: 90° about z.
  EXPECT_TRUE(a.linear().isApprox(
      Eigen::AngleAxisd(EIGEN_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  const Pose& b = poses.at("view_01.png");  // the folder is dropped
  EXPECT_TRUE(b.translation().isApprox(Eigen::Vector3d(0.4, 0.2, 0.1)));
  EXPECT_TRUE(b.linear().isApprox(a.linear(), 1e-12));
}

TEST(ToolPoses, ReadsTheBareList) {
  const auto poses = parseToolPoses(
      R"([{"image": "a.png", "xyz": [0, 0, 0.4], "quaternion_xyzw": [0, 0, 0, 1]}])", "p");
  ASSERT_EQ(poses.count("a.png"), 1u);
  EXPECT_TRUE(poses.at("a.png").linear().isIdentity());
}

TEST(ToolPoses, RefusesWhatIsNotAPoseListNamingTheKey) {
  const std::string q = R"("xyz": [0, 0, 0], "quaternion_xyzw": [0, 0, 0, 1])";
  struct Case {
    std::string text, key;
    ExitCode code;
  };
  const Case cases[] = {
      {"{", "not JSON", ExitCode::kMalformedFile},
      {R"({"format": "tableclear-tool-poses/1"})", "poses", ExitCode::kInvalidContent},
      {"[]", "poses", ExitCode::kInvalidContent},
      {"[{" + q + "}]", "poses[0].image", ExitCode::kInvalidContent},
      {R"([{"image": 3, )" + q + "}]", "poses[0].image", ExitCode::kInvalidContent},
      {R"([{"image": "views/", )" + q + "}]", "poses[0].image", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", )" + q + R"(}, {"image": "x/a.png", )" + q + "}]", "poses[1].image",
       ExitCode::kInvalidContent},
      {R"([{"image": "a.png"}])", "poses[0]", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "xyz": [0, 0], "quaternion_xyzw": [0, 0, 0, 1]}])", "poses[0].xyz",
       ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "xyz": [0, 0, "1"], "quaternion_xyzw": [0, 0, 0, 1]}])",
       "poses[0].xyz", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "xyz": [0, 0, 0], "quaternion_xyzw": [0, 0, 0, 0]}])",
       "poses[0].quaternion_xyzw", ExitCode::kInvalidContent},
      // Each component finite, the norm not: normalising would give a zero quaternion.
      {R"([{"image": "a.png", "xyz": [0, 0, 0], "quaternion_xyzw": [1e300, 1e300, 1e300, 1e300]}])",
       "poses[0].quaternion_xyzw", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "xyz": [0, 0, 1e400], "quaternion_xyzw": [0, 0, 0, 1]}])",
       "out of the range", ExitCode::kMalformedFile},
      {R"([{"image": "a.png", "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}])",
       "poses[0].matrix", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "matrix": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}])",
       "poses[0].matrix", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "matrix": [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}])",
       "poses[0].matrix", ExitCode::kInvalidContent},
      {R"([{"image": "a.png", "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}])",
       "poses[0].matrix", ExitCode::kInvalidContent},
  };
  for (const Case& c : cases) {
    const InputError e = refusalOf(c.text);
    EXPECT_EQ(e.code(), c.code) << c.text;
    EXPECT_NE(std::string(e.what()).find("poses.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << c.text << " → " << e.what();
  }
}

TEST(ToolPoses, AMissingFileIsFileNotFound) {
  try {
    readToolPoses("/no/such/poses.json");
    FAIL() << "read a file that does not exist";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kFileNotFound);
  }
}

}  // namespace
}  // namespace tableclear::calibration
