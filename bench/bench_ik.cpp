// IK of the Barrett WAM on 10,000 random reachable poses (FK of uniform random q within the
// limits, fixed seed), each from a random start, as in the test's round trip. Reports the
// per-pose time distribution (median, p95, max, ms) and the success rate as counters.
// Run: build/bench/bench_ik [--benchmark_repetitions=3]

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "tableclear/kinematics/ik.hpp"

namespace {

using tableclear::Pose;
using namespace tableclear::kinematics;

constexpr int kPoses = 10000;

struct Problem {
  Pose target;
  Eigen::VectorXd start;
};

Eigen::VectorXd randomWithinLimits(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.limits()[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

std::vector<Problem> makeProblems(const RobotModel& wam) {
  std::mt19937 rng(12345);
  IkWorkspace ws(wam);
  std::vector<Problem> problems;
  for (int i = 0; i < kPoses; ++i) {
    const Eigen::VectorXd answer = randomWithinLimits(wam, rng);
    problems.push_back({forwardKinematics(wam, answer, ws), randomWithinLimits(wam, rng)});
  }
  return problems;
}

double percentile(std::vector<double> values, double fraction) {
  const auto k = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

/// One iteration = one pose; the benchmark runs exactly kPoses iterations so each pose is
/// solved once per repetition.
void BM_WamIkRandomStart(benchmark::State& state, bool symmetric) {
  const RobotModel wam = RobotModel::barrettWam();
  const std::vector<Problem> problems = makeProblems(wam);
  IkWorkspace ws(wam);
  IkOptions options;
  std::vector<double> times_ms;
  times_ms.reserve(kPoses);
  int solved = 0;
  long iterations = 0;
  long restarts = 0;
  double worst_position = 0.0;
  std::size_t next = 0;
  for (auto _ : state) {
    const Problem& p = problems[next++ % problems.size()];
    options.seed = static_cast<std::uint32_t>(next);
    const auto begin = std::chrono::steady_clock::now();
    const IkResult r = symmetric ? solveIkSymmetricGrasp(wam, p.target, p.start, options, ws)
                                 : solveIk(wam, p.target, p.start, options, ws);
    const auto end = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r.q.data());
    times_ms.push_back(std::chrono::duration<double, std::milli>(end - begin).count());
    if (r.status == IkStatus::kSolved) {
      ++solved;
      worst_position = std::max(worst_position, r.position_error_m);
    }
    iterations += r.iterations;
    restarts += r.restarts;
  }
  const double n = static_cast<double>(times_ms.size());
  state.counters["median_ms"] = percentile(times_ms, 0.5);
  state.counters["p95_ms"] = percentile(times_ms, 0.95);
  state.counters["max_ms"] = *std::max_element(times_ms.begin(), times_ms.end());
  state.counters["success_rate"] = static_cast<double>(solved) / n;
  state.counters["iterations"] = static_cast<double>(iterations) / n;
  state.counters["restarts"] = static_cast<double>(restarts) / n;
  state.counters["max_position_error_m"] = worst_position;
}

/// Forward kinematics alone: the inner cost of every IK step.
void BM_WamForwardKinematics(benchmark::State& state) {
  const RobotModel wam = RobotModel::barrettWam();
  IkWorkspace ws(wam);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = randomWithinLimits(wam, rng);
  for (auto _ : state) benchmark::DoNotOptimize(forwardKinematics(wam, q, ws));
}

}  // namespace

BENCHMARK_CAPTURE(BM_WamIkRandomStart, pose, false)
    ->Iterations(kPoses)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WamIkRandomStart, symmetric_grasp, true)
    ->Iterations(kPoses)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WamForwardKinematics)->Unit(benchmark::kNanosecond);
BENCHMARK_MAIN();
