// The closed loop on the embedded default scene (7 objects) in MuJoCo: decision time per
// iteration (perception + state + planning + reachability; target ≤ 0.5 s, the thesis needed
// about 10 s) and the simulation's speed relative to real time. One run per benchmark
// iteration. Run: build/bench/bench_loop

#include <benchmark/benchmark.h>

#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/standard_backends.hpp"

namespace {

void BM_ClearDefaultScene(benchmark::State& st) {
  const tableclear::Scene scene = tableclear::defaultScene();
  const auto robot = tableclear::kinematics::RobotModel::barrettWam();
  const tableclear::pipeline::StandardLoopOptions
      options;  // a named object: GCC 12 warns on the default argument's temporary
  tableclear::pipeline::RunResult run;
  for (auto _ : st) {
    tableclear::pipeline::SimEnvironment env(scene, tableclear::sim::SimOptions{},
                                             tableclear::DepthNoiseOptions{});
    run = tableclear::pipeline::runLoop(env, robot, options);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, run.records.size()));
  st.counters["cleared"] = run.cleared;
  st.counters["actions"] = run.actions;
  st.counters["decision_ms_per_iteration"] = run.times.decisionMs() / n;
  st.counters["perception_ms_per_iteration"] = run.times.perception_ms / n;
  st.counters["observe_ms_per_iteration"] = run.times.observe_ms / n;
  st.counters["sim_s"] = run.times.execution_sim_s;
  st.counters["real_time_factor"] = run.times.execution_sim_s / (run.times.execution_ms / 1000.0);
}

}  // namespace

BENCHMARK(BM_ClearDefaultScene)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
