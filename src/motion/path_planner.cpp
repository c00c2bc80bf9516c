#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "arm_checker.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/motion/motion.hpp"

namespace tableclear::motion {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

/// A uniform/Gaussian sampler on the joint box driven by our own seeded generator, so that a
/// plan does not depend on OMPL's process-wide seed or on earlier plans.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::StateSampler(space),
        bounds_(space->as<ob::RealVectorStateSpace>()->getBounds()),
        gen_(seed) {}

  void sampleUniform(ob::State* state) override {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < bounds_.low.size(); ++i)
      v[i] = bounds_.low[i] + (bounds_.high[i] - bounds_.low[i]) * unit();
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* n = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < bounds_.low.size(); ++i)
      v[i] = clamp(i, n[i] + distance * (2.0 * unit() - 1.0));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* m = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t i = 0; i < bounds_.low.size(); ++i) {
      // Box–Muller from two of our own uniforms (std::normal_distribution is not portable).
      const double u1 = std::max(unit(), 1e-300);
      const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * unit());
      v[i] = clamp(i, m[i] + std_dev * g);
    }
  }

 private:
  double unit() { return (static_cast<double>(gen_()) + 0.5) / 4294967296.0; }
  double clamp(std::size_t i, double x) const {
    return std::min(bounds_.high[i], std::max(bounds_.low[i], x));
  }
  ob::RealVectorBounds bounds_;
  std::mt19937 gen_;
};

Eigen::VectorXd toVector(const ob::State* state, int dof) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Eigen::VectorXd>(v, dof);
}

void checkConfiguration(const kinematics::RobotModel& robot, const Eigen::VectorXd& q,
                        const char* which) {
  if (q.size() != robot.dof() || !robot.withinLimits(q))
    throw InvalidArgument(std::string("planPath: the ") + which +
                          " configuration has the wrong size or lies outside the limits");
}

/// RRT-Connect from start to goal; empty when no path within the time limit.
std::vector<Eigen::VectorXd> rrtConnect(const kinematics::RobotModel& robot, ArmChecker* checker,
                                        const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                        const PathPlannerOptions& options) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const int dof = robot.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(dof));
  ob::RealVectorBounds bounds(static_cast<unsigned>(dof));
  for (int i = 0; i < dof; ++i) {
    bounds.setLow(static_cast<unsigned>(i), robot.limits()[static_cast<std::size_t>(i)].lower);
    bounds.setHigh(static_cast<unsigned>(i), robot.limits()[static_cast<std::size_t>(i)].upper);
  }
  space->setBounds(bounds);
  std::uint32_t sampler_count = 0;
  const std::uint32_t seed = options.seed;
  space->setStateSamplerAllocator([seed, &sampler_count](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, seed + 7919u * sampler_count++);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [checker, dof](const ob::State* state) { return !checker->collides(toVector(state, dof)); });
  si->setStateValidityCheckingResolution(options.resolution_rad / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> s(space), g(space);
  for (int i = 0; i < dof; ++i) {
    s[static_cast<unsigned>(i)] = start[i];
    g[static_cast<unsigned>(i)] = goal[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setProblemDefinition(pdef);
  planner->setup();
  // The planner's own budget, or the caller's termination condition, whichever comes first.
  const Termination& stop = options.stop;
  const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options.time_limit_s),
      ob::PlannerTerminationCondition([&stop] { return stop(); })));
  std::vector<Eigen::VectorXd> out;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return out;
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  for (const ob::State* state : path->getStates()) out.push_back(toVector(state, dof));
  out.front() = start;
  out.back() = goal;
  return out;
}

/// Greedy pass (farthest free jump from each waypoint), then random shortcuts.
void shortcut(ArmChecker* checker, const PathPlannerOptions& options,
              std::vector<Eigen::VectorXd>* path) {
  std::vector<Eigen::VectorXd>& w = *path;
  std::vector<Eigen::VectorXd> out{w.front()};
  std::size_t i = 0;
  while (i + 1 < w.size()) {
    std::size_t j = w.size() - 1;
    while (j > i + 1 && checker->segmentCollides(w[i], w[j], options.resolution_rad)) --j;
    out.push_back(w[j]);
    i = j;
  }
  w.swap(out);
  std::mt19937 gen(options.seed ^ 0x9e3779b9u);
  for (int k = 0; k < options.shortcut_attempts && w.size() > 2; ++k) {
    const std::size_t n = w.size();
    const std::size_t a = gen() % (n - 2);
    const std::size_t b = a + 2 + gen() % (n - a - 2);
    if (!checker->segmentCollides(w[a], w[b], options.resolution_rad))
      w.erase(w.begin() + static_cast<std::ptrdiff_t>(a + 1),
              w.begin() + static_cast<std::ptrdiff_t>(b));
  }
}

}  // namespace

void PathPlannerOptions::validate() const {
  if (!(resolution_rad > 0.0) || !std::isfinite(resolution_rad))
    throw InvalidArgument("PathPlannerOptions: resolution_rad must be positive and finite");
  if (!(time_limit_s > 0.0) || !std::isfinite(time_limit_s))
    throw InvalidArgument("PathPlannerOptions: time_limit_s must be positive and finite");
  if (!(padding_m >= 0.0) || !std::isfinite(padding_m))
    throw InvalidArgument("PathPlannerOptions: padding_m must be finite and not negative");
  if (shortcut_attempts < 0)
    throw InvalidArgument("PathPlannerOptions: shortcut_attempts must not be negative");
}

const char* pathStatusName(PathResult::Status status) {
  switch (status) {
    case PathResult::Status::kSolved:
      return "solved";
    case PathResult::Status::kStartInCollision:
      return "start_in_collision";
    case PathResult::Status::kGoalInCollision:
      return "goal_in_collision";
    case PathResult::Status::kNoPath:
      return "no_path";
    case PathResult::Status::kStopped:
      return "stopped";
  }
  return "unknown";
}

PathResult planPath(const kinematics::RobotModel& robot, const CollisionWorld& world,
                    const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                    const PathPlannerOptions& options) {
  options.validate();
  checkConfiguration(robot, start, "start");
  checkConfiguration(robot, goal, "goal");
  const auto t0 = Clock::now();
  PathResult result;
  ArmChecker checker(robot, world, options.padding_m);
  auto finish = [&](PathResult::Status status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return result;
  };
  std::string what;
  if (checker.collides(start, &what))
    return finish(PathResult::Status::kStartInCollision, "start in collision: " + what);
  if (checker.collides(goal, &what))
    return finish(PathResult::Status::kGoalInCollision, "goal in collision: " + what);
  if (!checker.segmentCollides(start, goal, options.resolution_rad, &what)) {
    result.waypoints = {start, goal};
    result.direct = true;
    return finish(PathResult::Status::kSolved, "direct");
  }
  if (options.stop()) return finish(PathResult::Status::kStopped, kStoppedByTheCaller);
  std::vector<Eigen::VectorXd> path = rrtConnect(robot, &checker, start, goal, options);
  if (path.empty() && options.stop())
    return finish(PathResult::Status::kStopped, kStoppedByTheCaller);
  if (path.empty())
    return finish(PathResult::Status::kNoPath, "no path within " +
                                                   std::to_string(options.time_limit_s) +
                                                   " s (straight segment: " + what + ")");
  shortcut(&checker, options, &path);
  result.waypoints = std::move(path);
  return finish(PathResult::Status::kSolved,
                "rrt_connect, " + std::to_string(result.waypoints.size()) + " waypoints");
}

}  // namespace tableclear::motion
