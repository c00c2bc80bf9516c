// Planning time on random cluttered tasks made by state generation (fixed seeds), 4 to 24
// objects. Per object count, the same 20 scenes every run; counters give the median and the
// maximum over them. Scenes are a little less dense than bench_state's (0.02 m² per object):
// at 0.011 m² most scenes of 16 or more objects have a cycle of objects that each block all
// actions of another, and the planner proves them unsolvable in microseconds, which measures
// little. Run: build/bench/bench_plan

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace {

constexpr int kScenes = 20;

std::vector<tableclear::symbolic::State> tasks(int n) {
  std::vector<tableclear::symbolic::State> out;
  for (int i = 0; i < kScenes; ++i) {
    tableclear::RandomSceneOptions options;
    options.area_per_object_m2 = 0.02;
    const auto scene =
        tableclear::randomClutteredScene(n, 1000u + static_cast<unsigned>(i), options);
    const auto seen = tableclear::perceiveGroundTruth(scene);
    out.push_back(tableclear::geometry::generateState(seen.models, seen.table).state);
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void BM_Plan(benchmark::State& st) {
  const auto all = tasks(static_cast<int>(st.range(0)));
  std::vector<double> ms(all.size()), expanded(all.size());
  int solved = 0;
  for (auto _ : st) {
    solved = 0;
    for (size_t i = 0; i < all.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = tableclear::symbolic::plan(all[i]);
      ms[i] =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      expanded[i] = static_cast<double>(r.expanded);
      solved += r.status == tableclear::symbolic::PlanStatus::kSolved;
      benchmark::DoNotOptimize(r);
    }
  }
  st.counters["median_ms"] = median(ms);
  st.counters["max_ms"] = *std::max_element(ms.begin(), ms.end());
  st.counters["median_expanded"] = median(expanded);
  st.counters["max_expanded"] = *std::max_element(expanded.begin(), expanded.end());
  st.counters["solved"] = solved;
  st.counters["tasks"] = static_cast<double>(all.size());
}

/// Synthetic worst cases: objects in a row, each blocking grasps (probability 0.5) and pushes
/// (0.3 per direction) of its neighbours up to three away, push costs as state generation
/// makes them. Much denser in blocking than real scenes.
void BM_PlanChain(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  std::mt19937 rng(7);
  std::vector<tableclear::symbolic::State> all;
  for (int t = 0; t < 10; ++t) {
    auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
    tableclear::symbolic::State s;
    for (int i = 0; i < n; ++i)
      s.objects.push_back(tableclear::symbolic::ObjectInfo{"o" + std::to_string(i)});
    for (auto& o : s.objects) {
      for (auto& c : o.push_cost)
        c = chance(0.5) ? 1 : 1 + std::uniform_int_distribution<int>(0, chance(0.7) ? 9 : 148)(rng);
    }
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        if (a == b || std::abs(a - b) > 3) continue;
        if (chance(0.5)) s.block_grasp.push_back({a, b});
        for (int d = 0; d < 4; ++d) {
          if (chance(0.3)) s.block_push.push_back({a, b, d});
        }
      }
    }
    s.canonicalize();
    all.push_back(s);
  }
  std::vector<double> ms(all.size()), expanded(all.size());
  for (auto _ : st) {
    for (size_t i = 0; i < all.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = tableclear::symbolic::plan(all[i]);
      ms[i] =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      expanded[i] = static_cast<double>(r.expanded);
    }
  }
  st.counters["median_ms"] = median(ms);
  st.counters["max_ms"] = *std::max_element(ms.begin(), ms.end());
  st.counters["median_expanded"] = median(expanded);
  st.counters["max_expanded"] = *std::max_element(expanded.begin(), expanded.end());
}

}  // namespace

BENCHMARK(BM_PlanChain)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Arg(20)
    ->Arg(24)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_Plan)->DenseRange(4, 24, 4)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
