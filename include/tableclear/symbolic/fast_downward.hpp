#pragma once
/// \file fast_downward.hpp
/// Optional adapter to the Fast Downward planner (not a Debian package: the user points
/// `executable` at their `fast-downward.py`). Writes the PDDL, runs
/// `EXECUTABLE domain.pddl problem.pddl --search SEARCH`, reads `sas_plan`.
///
/// The work folder holds domain.pddl, problem.pddl, sas_plan and fd.log (the planner's stdout
/// and stderr together). The planner runs with that folder as its cwd, stdin from /dev/null, in
/// a process group of its own, so that a timeout kills the translator and search processes that
/// fast-downward.py starts and not only the driver. POSIX only.

#include <chrono>
#include <string>
#include <vector>

#include "tableclear/symbolic/planner.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::symbolic {

struct FastDownwardOptions {
  /// Path of fast-downward.py (or a wrapper); a name without '/' is looked up on PATH.
  std::string executable;
  std::string search = "astar(blind())";  ///< passed as --search
  /// Wall-clock limit for the whole run (translate + search), > 0.
  std::chrono::milliseconds timeout{std::chrono::seconds(60)};
  /// Folder for domain.pddl, problem.pddl, sas_plan and fd.log, created if missing and kept
  /// afterwards (a sas_plan already there is deleted first); empty = a fresh temporary folder,
  /// removed afterwards.
  std::string work_dir;
};

/// The argv that planWithFastDownward runs (exposed for tests).
std::vector<std::string> fastDownwardCommand(const FastDownwardOptions& options,
                                             const std::string& domain_path,
                                             const std::string& problem_path);

/// Parses a sas_plan file: one "(action args…)" per line, ';' comments (the last one says
/// "; cost = N (general cost)"). Action names are matched case-insensitively against the
/// problem's PDDL object names (pddlObjectNames) in both the lifted form "(push o0 dir1)",
/// "(grasp o0)", "(singulate o0)" and the thesis's grounded form "(push-o0-dir1)" / "(grasp-o0)".
/// Blank lines are skipped; leading/trailing whitespace and CRLF are accepted. An object name may
/// contain '-': in "push-NAME-dirK" the direction is what follows the last '-'.
/// \param[out] reported_cost the cost from the comment, or −1 if absent
/// \throws InputError "SOURCE:LINE: ...": kMalformedFile for a line that is neither an action
///   nor a comment, an action other than grasp/push/singulate, a wrong number of arguments or an
///   unreadable cost comment; kInvalidContent for an unknown object or direction (as
///   readProblem).
std::vector<Action> parseSasPlan(const std::string& text, const State& state,
                                 const std::string& source, int* reported_cost = nullptr);

/// Runs Fast Downward on `state`. kSolved with the plan and its cost (the plan replayed with
/// validatePlan, the cost recomputed with actionCost and checked against the reported one);
/// kUnsolvable when it finds no plan (Fast Downward's exit codes 10 TRANSLATE_UNSOLVABLE,
/// 11 SEARCH_UNSOLVABLE, 12 SEARCH_UNSOLVED_INCOMPLETE); kTimeout when it runs past `timeout`
/// (its process group is killed with SIGKILL). expanded/generated are the last counts in its log
/// (0 if none); time_ms is the wall time of the run.
/// \throws InvalidArgument for a timeout ≤ 0, an empty search or an invalid state.
/// \throws InputError kFileNotFound when the executable is missing, not an executable file, or
///   cannot be executed; kOutputError when the work folder or its files cannot be written;
///   kInternal (ExitCode::kInternal) for any other exit code, a death by signal, exit 0 without
///   a sas_plan, and a plan that cannot be read, is invalid under docs/design.md's semantics or
///   whose cost disagrees (Fast Downward disagreeing with our own PDDL is a bug on one side). The
///   message carries the planner's last 10 output lines, and the log's path when work_dir is
///   set (a temporary folder is removed with its log).
PlanResult planWithFastDownward(const State& state, const FastDownwardOptions& options);

}  // namespace tableclear::symbolic
