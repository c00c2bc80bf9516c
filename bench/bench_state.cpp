// State generation on random cluttered scenes (fixed seeds): object models from ground truth,
// then the facts. Run: build/bench/bench_state [--benchmark_repetitions=5]

#include <benchmark/benchmark.h>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/geometry/state_generator.hpp"

namespace {

constexpr std::uint32_t kSeed = 42;

/// Facts only (what the thesis timed at about 2 s for 8 objects): models are built once.
void BM_StateFacts(benchmark::State& st) {
  const auto scene = tableclear::randomClutteredScene(static_cast<int>(st.range(0)), kSeed);
  const auto seen = tableclear::perceiveGroundTruth(scene);
  size_t facts = 0;
  for (auto _ : st) {
    auto r = tableclear::geometry::generateState(seen.models, seen.table);
    facts = r.state.on.size() + r.state.block_grasp.size() + r.state.block_push.size();
    benchmark::DoNotOptimize(r);
  }
  st.counters["objects"] = static_cast<double>(seen.models.size());
  st.counters["facts"] = static_cast<double>(facts);
}

/// Object models from ground truth (ray-cast top surfaces, hulls, PCA).
void BM_ObjectModels(benchmark::State& st) {
  const auto scene = tableclear::randomClutteredScene(static_cast<int>(st.range(0)), kSeed);
  for (auto _ : st) benchmark::DoNotOptimize(tableclear::perceiveGroundTruth(scene));
  st.counters["objects"] = static_cast<double>(scene.objects.size());
}

/// Both: what `tableclear state` does per scene.
void BM_StateTotal(benchmark::State& st) {
  const auto scene = tableclear::randomClutteredScene(static_cast<int>(st.range(0)), kSeed);
  for (auto _ : st) {
    const auto seen = tableclear::perceiveGroundTruth(scene);
    benchmark::DoNotOptimize(tableclear::geometry::generateState(seen.models, seen.table));
  }
}

}  // namespace

BENCHMARK(BM_StateFacts)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObjectModels)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StateTotal)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
