// `tableclear reach`: which actions of a scene the arm can reach, and an IK benchmark.

#include <algorithm>
#include <memory>
#include <random>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "scene_state.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/reach/reach_json.hpp"
#include "tableclear/reach/reachability.hpp"

namespace tableclear::cli {
namespace {

struct ReachArgs {
  std::string scene_path;
  std::string json_out;
  int benchmark = 0;
  unsigned seed = 1;
  bool quiet = false;
  RobotArgs robot;
};

int runSceneReach(const ReachArgs& args) {
  const SceneState ss = sceneState(args.scene_path);
  const kinematics::RobotModel robot = sceneRobot(ss.scene, args.robot);
  kinematics::IkWorkspace workspace(robot);
  const reach::ReachOptions options;
  reach::ReachDocument doc;
  doc.scene = ss.scene.name;
  if (!args.quiet) {
    fmt::print("scene '{}': {} objects; arm {} ({} DoF) mounted at ({:.3f}, {:.3f}, {:.3f})\n",
               ss.scene.name, ss.seen.models.size(), robot.source(), robot.dof(),
               robot.mount().translation().x(), robot.mount().translation().y(),
               robot.mount().translation().z());
    fmt::print("{:<22} {:<14} {:<14} {:<14} {:<14} {:<14}\n", "object", "grasp", "push dir1",
               "push dir2", "push dir3", "push dir4");
  }
  for (size_t i = 0; i < ss.seen.models.size(); ++i) {
    const auto& state_object = ss.result.state.objects[i];
    reach::ReachDocumentObject entry;
    entry.name = state_object.name;
    std::string line = fmt::format("{:<22} ", state_object.name);
    auto query = [&](const symbolic::Action& action, bool exists) {
      if (!exists) {
        line += fmt::format("{:<14} ", "-");
        return reach::ReachDocumentAction{};
      }
      const auto waypoints =
          geometry::actionWaypoints(ss.result, action, ss.seen.table, options.waypoints);
      const pipeline::ActionReach r =
          reach::reachWaypoints(robot, workspace, waypoints, robot.home(), options);
      doc.ik_ms_total += r.time_ms;
      line +=
          fmt::format("{:<14} ", fmt::format("{} {:.2f}ms", r.reachable ? "yes" : "NO", r.time_ms));
      return reach::reachDocumentAction(r, waypoints.size());
    };
    entry.grasp = query(symbolic::Action::grasp(static_cast<int>(i)), state_object.grasp_feasible);
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      entry.pushes[static_cast<size_t>(d)] =
          query(symbolic::Action::push(static_cast<int>(i), d),
                state_object.push_feasible[static_cast<size_t>(d)]);
    }
    doc.objects.push_back(std::move(entry));
    if (!args.quiet) fmt::print("{}\n", line);
  }
  if (!args.quiet) {
    fmt::print(
        "('-': the action does not exist — gripper does not fit, push too long or off the "
        "table)\n");
    fmt::print("IK time, all actions: {:.2f} ms\n", doc.ik_ms_total);
  }
  if (!args.json_out.empty()) {
    writeFileAtomically(args.json_out, reach::reachToJson(doc));
    if (!args.quiet) fmt::print("wrote {}\n", args.json_out);
  }
  return 0;
}

int runBenchmark(const ReachArgs& args) {
  const kinematics::RobotModel robot = sceneRobot(Scene{}, args.robot);
  kinematics::IkWorkspace workspace(robot);
  std::mt19937 rng(args.seed);
  const int n = args.benchmark;
  std::vector<double> ms;
  ms.reserve(static_cast<size_t>(n));
  int solved = 0;
  double max_position_error = 0.0, max_orientation_error = 0.0;
  auto randomQ = [&] {
    Eigen::VectorXd q(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) {
      const auto& l = robot.limits()[static_cast<size_t>(j)];
      q[j] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
    }
    return q;
  };
  kinematics::IkOptions options;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd goal_q = randomQ();
    const Pose target = kinematics::forwardKinematics(robot, goal_q, workspace);
    const Eigen::VectorXd start = randomQ();
    options.seed = args.seed + static_cast<unsigned>(i);
    const kinematics::IkResult r = kinematics::solveIk(robot, target, start, options, workspace);
    ms.push_back(r.time_ms);
    if (r.status == kinematics::IkStatus::kSolved) {
      ++solved;
      max_position_error = std::max(max_position_error, r.position_error_m);
      max_orientation_error = std::max(max_orientation_error, r.orientation_error_rad);
    }
    if (!args.quiet && n >= 10 && (i + 1) % (n / 10) == 0) {
      fmt::print(stderr, "  {}/{} poses\n", i + 1, n);
    }
  }
  std::sort(ms.begin(), ms.end());
  auto quantile = [&](double q) {
    return ms.empty() ? 0.0 : ms[static_cast<size_t>(q * (ms.size() - 1))];
  };
  nlohmann::ordered_json doc;
  doc["samples"] = n;
  doc["success_rate"] = n ? static_cast<double>(solved) / n : 0.0;
  doc["median_ms"] = quantile(0.5);
  doc["p95_ms"] = quantile(0.95);
  doc["max_ms"] = ms.empty() ? 0.0 : ms.back();
  doc["max_position_error_m"] = max_position_error;
  doc["max_orientation_error_rad"] = max_orientation_error;
  doc["seed"] = args.seed;
  if (!args.quiet) fmt::print("{}\n", doc.dump(2));
  if (!args.json_out.empty()) writeFileAtomically(args.json_out, doc.dump(2) + "\n");
  return 0;
}

}  // namespace

Command addReachCommand(CLI::App& app) {
  auto args = std::make_shared<ReachArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reach",
      "Which grasps and pushes of a scene the arm can reach (IK of every waypoint); IK benchmark");
  cmd->add_option("scene", args->scene_path,
                  "tableclear-scene/1 file (default: the embedded scene)");
  cmd->add_option("--json", args->json_out, "write the result as JSON");
  cmd->add_option(
         "--benchmark", args->benchmark,
         "instead: solve N random reachable poses (FK of random joints) from random starts")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", args->seed, "seed of --benchmark")->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  addRobotOptions(cmd, args->robot);
  return [args] {
    if (args->benchmark > 0) {
      if (!args->scene_path.empty())
        throw InputError(ExitCode::kUsage, "--benchmark takes no scene");
      return runBenchmark(*args);
    }
    return runSceneReach(*args);
  };
}

}  // namespace tableclear::cli
