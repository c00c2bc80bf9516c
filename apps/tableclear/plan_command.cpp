// `tableclear plan`: the cheapest plan for a symbolic state, from PDDL or a state document.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>
#include "commands.hpp"
#include "scene_state.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/geometry/state_json.hpp"
#include "tableclear/reach/reachability.hpp"
#include "tableclear/symbolic/backtracking.hpp"
#include "tableclear/symbolic/fast_downward.hpp"
#include "tableclear/symbolic/pddl.hpp"
#include "tableclear/symbolic/plan_json.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::cli {
namespace {

struct PlanArgs {
  std::string problem_path;
  std::string domain_path;
  std::string state_path;
  std::string scene_path;
  std::string json_out;
  std::string planner = "tableclear";
  std::string fd_path;
  std::string fd_search = symbolic::FastDownwardOptions{}.search;
  double deadline_s = 10.0;
  bool quiet = false;
  RobotArgs robot;
};

symbolic::State loadState(const PlanArgs& args) {
  if (!args.state_path.empty()) {
    if (!args.problem_path.empty() || !args.domain_path.empty()) {
      throw InputError(ExitCode::kUsage, "give either a PDDL problem or --state, not both");
    }
    return geometry::stateFromJson(readTextFile(args.state_path), args.state_path).state;
  }
  if (args.problem_path.empty()) {
    throw InputError(ExitCode::kUsage, "give a PDDL problem file or --state STATE.json");
  }
  symbolic::ProblemInfo info;
  symbolic::State state =
      symbolic::readProblem(readTextFile(args.problem_path), args.problem_path, &info);
  if (!args.domain_path.empty()) {
    symbolic::applyGroundedDomain(readTextFile(args.domain_path), args.domain_path, state);
  } else if (!info.had_push_costs) {
    fmt::print(stderr,
               "tableclear: warning: {} gives no push costs and no --domain was given: every "
               "push costs 1\n",
               args.problem_path);
  }
  return state;
}

int exitCodeOf(symbolic::PlanStatus status) {
  switch (status) {
    case symbolic::PlanStatus::kSolved:
      return static_cast<int>(ExitCode::kOk);
    case symbolic::PlanStatus::kUnsolvable:
      return static_cast<int>(ExitCode::kNoSolution);
    case symbolic::PlanStatus::kTimeout:
      return static_cast<int>(ExitCode::kLimitReached);
  }
  return static_cast<int>(ExitCode::kInternal);
}

int runPlan(const PlanArgs& args) {
  const auto deadline = std::chrono::milliseconds(static_cast<long long>(args.deadline_s * 1000.0));
  symbolic::PlanResult result;
  symbolic::State state;
  std::optional<symbolic::BacktrackingResult> backtracking;
  if (!args.scene_path.empty()) {
    if (!args.problem_path.empty() || !args.state_path.empty() || args.planner != "tableclear") {
      throw InputError(ExitCode::kUsage,
                       "--scene plans with tableclear's planner from the scene alone");
    }
    // Backtracking on the arm's real reachability (thesis Algorithm 2).
    const SceneState ss = sceneState(args.scene_path);
    const kinematics::RobotModel robot = sceneRobot(ss.scene, args.robot);
    reach::ArmOracle oracle(robot, ss.result, ss.seen.table);
    symbolic::BacktrackingOptions options;
    options.planner.deadline = deadline;
    backtracking = symbolic::planWithBacktracking(ss.result.state, oracle, options);
    result = backtracking->result;
    state = backtracking->state;
    if (!args.quiet) {
      fmt::print("scene '{}': {} reachability queries, IK {:.2f} ms\n", ss.scene.name,
                 oracle.queries(), oracle.ikTimeMs());
      for (const auto& b : backtracking->backtracks) {
        fmt::print("  backtrack: {} — {}\n", symbolic::toString(b.action, state), b.reason);
      }
      for (symbolic::ObjectId o : backtracking->unactionable) {
        fmt::print("  dropped from the goal (no reachable action): {}\n",
                   state.objects[static_cast<size_t>(o)].name);
      }
      for (symbolic::ObjectId o : backtracking->uncleared) {
        fmt::print("  dropped from the goal (cannot be cleared): {}\n",
                   state.objects[static_cast<size_t>(o)].name);
      }
    }
  } else {
    state = loadState(args);
  }
  if (backtracking) {
    // planned above
  } else if (args.planner == "fast-downward") {
    if (args.fd_path.empty()) {
      throw InputError(ExitCode::kUsage,
                       "--planner fast-downward needs --fd PATH (fast-downward.py)");
    }
    symbolic::FastDownwardOptions fd;
    fd.executable = args.fd_path;
    fd.search = args.fd_search;
    fd.timeout = deadline;
    result = symbolic::planWithFastDownward(state, fd);
  } else {
    symbolic::PlannerOptions options;
    options.deadline = deadline;
    result = symbolic::plan(state, options);
  }

  std::string json_text;
  if (!args.json_out.empty()) {
    symbolic::PlanDocument doc = symbolic::planDocument(result, args.planner);
    if (backtracking) {
      doc.backtracking = symbolic::PlanDocumentBacktracking{
          backtracking->backtracks, backtracking->unactionable, backtracking->uncleared};
    }
    json_text = symbolic::planToJson(doc, state);
  }
  if (!args.quiet) {
    fmt::print("{} objects, {} in the goal; planner {}\n", state.numObjects(),
               state.goalObjects().size(), args.planner);
    if (result.status == symbolic::PlanStatus::kSolved) {
      fmt::print("solved: cost {}, {} actions\n", result.cost, result.plan.size());
      for (size_t i = 0; i < result.plan.size(); ++i) {
        fmt::print("  {:>3}. {}  (cost {})\n", i + 1, symbolic::toString(result.plan[i], state),
                   symbolic::actionCost(result.plan[i], state));
      }
    } else {
      fmt::print("{}: {}\n", symbolic::planStatusName(result.status), result.message);
    }
    fmt::print("expanded {} states, generated {}, {:.3f} ms\n", result.expanded, result.generated,
               result.time_ms);
  }
  if (!args.json_out.empty()) {
    writeFileAtomically(args.json_out, json_text);
    if (!args.quiet) fmt::print("wrote {}\n", args.json_out);
  }
  return exitCodeOf(result.status);
}

}  // namespace

Command addPlanCommand(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Cheapest sequence of pushes and grasps that removes every object (optimal)");
  cmd->add_option(
      "problem", args->problem_path,
      "PDDL problem (as `tableclear state --pddl-dir` writes it, or the thesis's style)");
  cmd->add_option("--domain", args->domain_path,
                  "PDDL domain; a thesis-style grounded domain supplies the push costs");
  cmd->add_option("--state", args->state_path, "a tableclear-state/1 JSON file instead of PDDL");
  cmd->add_option("--scene", args->scene_path,
                  "a scene: its state, then planning with backtracking on the arm's reachability");
  cmd->add_option("--json", args->json_out, "write the tableclear-plan/1 document to this file");
  cmd->add_option("--planner", args->planner, "tableclear (default) or fast-downward")
      ->check(CLI::IsMember({"tableclear", "fast-downward"}));
  cmd->add_option("--fd", args->fd_path, "path of fast-downward.py (with --planner fast-downward)");
  cmd->add_option("--search", args->fd_search, "Fast Downward search")->capture_default_str();
  cmd->add_option("--deadline", args->deadline_s, "planning time limit, s")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 86400.0));
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  addRobotOptions(cmd, args->robot);
  return [args] { return runPlan(*args); };
}

}  // namespace tableclear::cli
