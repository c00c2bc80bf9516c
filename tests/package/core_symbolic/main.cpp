// The core + symbolic consumer of the package test: the embedded scene (core) and a plan over
// facts written by hand (symbolic) — b blocks a's grasp and sits on c — through the installed
// headers and libraries only. consume.cmake checks the printed lines.

#include <cstdio>

#include "tableclear/core/scene_io.hpp"
#include "tableclear/symbolic/pddl.hpp"
#include "tableclear/symbolic/planner.hpp"

int main() {
  namespace tc = tableclear;
  const tc::Scene scene = tc::defaultScene();
  std::printf("scene: %zu objects\n", scene.objects.size());

  tc::symbolic::State state;
  for (const char* name : {"a", "b", "c"}) state.objects.push_back({name});
  state.block_grasp.push_back({1, 0});  // b blocks the grasp of a
  state.on.push_back({1, 2});           // b is on c
  const tc::symbolic::PlanResult plan = tc::symbolic::plan(state);
  std::printf("plan: %s, %zu actions, cost %d\n", tc::symbolic::planStatusName(plan.status),
              plan.plan.size(), plan.cost);
  std::printf("pddl: %zu bytes\n", tc::symbolic::writeProblem(state).size());
  return plan.status == tc::symbolic::PlanStatus::kSolved && plan.plan.size() == 3 ? 0 : 1;
}
