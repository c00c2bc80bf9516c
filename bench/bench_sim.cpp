// Speed of the MuJoCo world: rendering a 640×480 frame, and simulated vs real time of a push and
// a grasp (counter `realtime_factor` = simulated seconds / wall seconds of the action).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "tableclear/core/scene_io.hpp"
#include "tableclear/sim/world.hpp"

namespace {

using tableclear::Pose;
using tableclear::Scene;
using tableclear::geometry::Waypoint;

const std::string kScene = std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/comparison1.json";

Pose downPose(const Eigen::Vector3d& closing_point) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::Vector3d(-1.0, 1.0, -1.0).asDiagonal();  // approach down, closing along +y
  p.translation() = closing_point;
  return p;
}

Pose raised(Pose p, double dz) {
  p.translation().z() += dz;
  return p;
}

/// A box alone on the table, pushed 0.1 m along +x or grasped.
Scene boxScene() {
  Scene s;
  s.name = "bench_box";
  tableclear::SceneObject o;
  o.name = "box";
  o.size = Eigen::Vector3d(0.05, 0.05, 0.05);
  o.pose = tableclear::poseFromXyzRpy({0.7, 0.0, 0.025}, Eigen::Vector3d::Zero());
  o.mass = 0.15;
  s.objects.push_back(o);
  return s;
}

std::vector<Waypoint> pushWaypoints() {
  const Pose pushing = downPose({0.595, 0.0, 0.0275});
  Pose final_pose = pushing;
  final_pose.translation().x() += 0.15;
  Pose midway = pushing;
  midway.translation() = 0.5 * (pushing.translation() + final_pose.translation());
  return {{"pre-push", raised(pushing, 0.3)},
          {"pushing", pushing},
          {"midway", midway},
          {"final", final_pose},
          {"post-push", raised(final_pose, 0.3)}};
}

std::vector<Waypoint> graspWaypoints() {
  const Pose grasp = downPose({0.7, 0.0, 0.0275});
  return {{"approach", raised(grasp, 0.1)}, {"grasp", grasp}, {"post-grasp", raised(grasp, 0.3)}};
}

void BM_RenderDepth(benchmark::State& state) {
  tableclear::sim::World world(tableclear::readScene(kScene));
  world.renderDepth();  // the GL context is made on the first call
  for (auto _ : state) benchmark::DoNotOptimize(world.renderDepth());
}
BENCHMARK(BM_RenderDepth)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthAndRgb(benchmark::State& state) {
  tableclear::sim::World world(tableclear::readScene(kScene));
  tableclear::DepthFrame depth;
  tableclear::sim::RgbImage rgb;
  world.render(&depth, &rgb);
  for (auto _ : state) world.render(&depth, &rgb);
}
BENCHMARK(BM_RenderDepthAndRgb)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WorldConstruction(benchmark::State& state) {
  const Scene scene = tableclear::readScene(kScene);
  for (auto _ : state) tableclear::sim::World world(scene);  // compile + 500 settling steps
}
BENCHMARK(BM_WorldConstruction)->Unit(benchmark::kMillisecond)->UseRealTime();

template <bool kGrasp>
void BM_Action(benchmark::State& state) {
  const Scene scene = boxScene();
  double sim = 0.0, wall = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    tableclear::sim::World world(scene);
    state.ResumeTiming();
    const auto out = kGrasp ? world.grasp(graspWaypoints()) : world.push(pushWaypoints());
    sim += out.sim_seconds;
    wall += out.wall_seconds;
  }
  state.counters["sim_s"] = benchmark::Counter(sim, benchmark::Counter::kAvgIterations);
  state.counters["realtime_factor"] = wall > 0 ? sim / wall : 0.0;
}
void BM_Push(benchmark::State& state) { BM_Action<false>(state); }
void BM_Grasp(benchmark::State& state) { BM_Action<true>(state); }
BENCHMARK(BM_Push)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Grasp)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
