// Example 2: from a scene to a plan — the symbolic half of the system.
//
//   ./build/examples/02_state_and_plan [SCENE.json]
//
// Without an argument it uses the 7-object scene compiled into the library (data/scenes/
// default.json); any scene of data/scenes/ works. Steps:
//   1. "perfect perception": model every object from the scene's ground truth, as perception
//      would from a clean view from above (no point cloud, no noise);
//   2. state generation: the facts on / block_grasp / block_push and the push costs, from
//      collision queries between the objects' hulls and the gripper;
//   3. planning: the cheapest sequence of grasps and pushes that removes every object, from the
//      facts alone (the planner never sees geometry).

#include <cstdio>
#include <exception>
#include <string>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/planner.hpp"

int main(int argc, char** argv) {
  namespace tc = tableclear;
  try {
    // A bad file throws an InputError naming the file and the key.
    const tc::Scene scene = argc > 1 ? tc::readScene(argv[1]) : tc::defaultScene();

    // 1. Object models (top-surface points, hulls, principal directions) and the table plane.
    const tc::PerfectPerceptionResult seen = tc::perceiveGroundTruth(scene);
    std::printf("scene '%s': %zu objects seen\n", scene.name.c_str(), seen.models.size());

    // 2. The symbolic state: facts and costs, plus the poses behind them (result.objects).
    const tc::geometry::StateResult result = tc::geometry::generateState(seen.models, seen.table);
    const tc::symbolic::State& state = result.state;

    // 3. The optimal plan. Running out of time or having no plan are statuses.
    const tc::symbolic::PlanResult plan = tc::symbolic::plan(state);
    if (plan.status != tc::symbolic::PlanStatus::kSolved) {
      std::printf("no plan: %s (%s)\n", tc::symbolic::planStatusName(plan.status),
                  plan.message.c_str());
      return 1;
    }
    std::printf("plan of cost %d (%lld states expanded, %.2f ms):\n", plan.cost,
                static_cast<long long>(plan.expanded), plan.time_ms);
    for (const tc::symbolic::Action& a : plan.plan) {
      std::printf("  %-22s cost %d\n", tc::symbolic::toString(a, state).c_str(),
                  tc::symbolic::actionCost(a, state));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
