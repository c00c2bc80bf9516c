#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/geometry/gripper.hpp"

namespace tableclear::geometry {
namespace {

TEST(Gripper, OpenPartsLeaveTheOpeningBetweenTheFingers) {
  const GripperParams p;
  const auto parts = gripperParts(p, true);
  ASSERT_EQ(parts.size(), 3u);
  // Inner faces of the fingers are opening/2 from the closing point.
  EXPECT_NEAR(parts[0].center.y() - 0.5 * parts[0].size.y(), 0.5 * p.opening_m, 1e-12);
  EXPECT_NEAR(parts[1].center.y() + 0.5 * parts[1].size.y(), -0.5 * p.opening_m, 1e-12);
  // Fingers centred on the closing point along the approach; palm above (−z).
  EXPECT_NEAR(parts[0].center.z(), 0.0, 1e-12);
  EXPECT_NEAR(parts[0].size.z(), p.finger_height_m, 1e-12);
  EXPECT_LT(parts[2].center.z(), 0.0);
  EXPECT_NEAR(parts[2].center.z() - 0.5 * parts[2].size.z(),
              -p.finger_height_m / 2 - (p.height_m - p.finger_height_m), 1e-12);
}

TEST(Gripper, ClosedFingersAreClosingApart) {
  const GripperParams p;
  const auto parts = gripperParts(p, false);
  EXPECT_NEAR(parts[0].center.y() - 0.5 * parts[0].size.y(), 0.5 * p.closing_m, 1e-12);
}

TEST(Gripper, MeshBoundsMatchTheParameters) {
  const GripperParams p;
  const auto open = gripperMesh(p, true);
  EXPECT_EQ(open.triangles.size(), 36u);
  const auto b = open.bounds();
  EXPECT_NEAR(b.sizes().x(), p.depth_m, 1e-12);
  EXPECT_NEAR(b.sizes().y(), p.opening_m + 2 * p.finger_width_m, 1e-12);
  EXPECT_NEAR(b.sizes().z(), p.height_m, 1e-12);
  EXPECT_NEAR(
      open.volume(),
      2 * p.depth_m * p.finger_width_m * p.finger_height_m +
          p.depth_m * (p.opening_m + 2 * p.finger_width_m) * (p.height_m - p.finger_height_m),
      1e-12);
}

TEST(Gripper, ValidateNamesTheBadField) {
  GripperParams p;
  p.closing_m = 0.08;
  try {
    p.validate();
    FAIL() << "expected tableclear::InvalidArgument";
  } catch (const tableclear::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("closing_m"), std::string::npos) << e.what();
  }
  p = GripperParams{};
  p.depth_m = -1;
  EXPECT_THROW(p.validate(), tableclear::InvalidArgument);
  EXPECT_NO_THROW(GripperParams{}.validate());
}

}  // namespace
}  // namespace tableclear::geometry
