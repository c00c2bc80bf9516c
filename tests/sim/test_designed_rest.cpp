// The designed scenes rest in MuJoCo as generated: after the world's settling (1 s) and after
// one more simulated second, no object has moved more than 5 mm from its generated pose and none
// has fallen — bridges stay on their supports, objects at the table's edge stay on it.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tableclear/core/designed_scenes.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim {
namespace {

void expectAtRest(const Scene& scene, const World& world, const std::string& when) {
  const std::vector<ObjectPose> now = world.objects();
  ASSERT_EQ(now.size(), scene.objects.size());
  for (std::size_t i = 0; i < now.size(); ++i) {
    const double moved = (now[i].pose.translation() - scene.objects[i].pose.translation()).norm();
    EXPECT_LE(moved, 0.005) << scene.name << " " << now[i].name << " " << when;
    EXPECT_EQ(now[i].placement, Placement::kOnTable)
        << scene.name << " " << now[i].name << " " << when << ": "
        << placementName(now[i].placement);
  }
}

TEST(DesignedScenesInMuJoCo, EveryObjectRests) {
  for (Arrangement a : allArrangements()) {
    for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
      const Scene scene = generateDesignedScene(a, seed);
      SimOptions settled;
      const World after_settling(scene, settled);
      expectAtRest(scene, after_settling, "after settling");
      SimOptions longer = settled;
      longer.settle_steps +=
          static_cast<int>(std::lround(1.0 / settled.timestep_s));  // one more second
      const World one_second_later(scene, longer);
      EXPECT_NEAR(one_second_later.simTime(), after_settling.simTime() + 1.0, 1e-9);
      expectAtRest(scene, one_second_later, "one second later");
    }
  }
}

}  // namespace
}  // namespace tableclear::sim
