#pragma once
/// \file trace.hpp
/// The loop's records as JSON documents: one `trace.jsonl` line per iteration and the run's
/// `summary.json` (format `tableclear-run/1`). Timings live only under keys named `times_ms`,
/// `timings_s`, `path_planning_ms_median` and `ms` (look_again's), so two runs with the same
/// seed give documents that are identical once those keys are removed (timingFreeJson does
/// that, for tests and diffs).

#include <string>

#include "tableclear/pipeline/loop.hpp"

namespace tableclear::pipeline {

/// One line of trace.jsonl (no trailing newline): observation summary, perceived objects,
/// facts, the rung of the clearance ladder, plan, backtracks, dropped objects, the executed
/// action with its waypoints and joint configurations, its outcome and the time of each stage.
/// Issue 17's keys appear only where they apply, so other traces read as before: an ambiguous
/// object has "ambiguous":true and "singulation":{"status","end","length_m","cost"} (one taken
/// for one object after LoopOptions::max_singulations: "singulation":{"status":
/// "too_many_singulations"}); the facts "ik_unfeasible_singulate" when there are some; an
/// executed singulation "action":{…,"kind":"singulate","singulation":{"end","direction",
/// "length_m","clearance_m","cost","pushing_position","part_centroid"}}.
std::string traceLine(const IterationRecord& record);

struct RunInfo {
  std::string scene;       ///< scene name
  int objects_total = 0;   ///< objects in the scene at the start
  std::string strategy;    ///< "planner", "grasp-only", …
  std::string perception;  ///< "point_cloud" or "ground_truth"
  unsigned seed = 0;
  std::string arm = "floating";  ///< "floating", or the arm's model ("wam7")
  /// The injected faults' spec (faults.hpp: faultSpec); written as "faults" unless "none".
  std::string faults = "none";
  /// The run was interrupted by the user (SIGINT/SIGTERM: `tableclear run`, `bench`); written as
  /// "interrupted": true only then.
  bool interrupted = false;
};

/// summary.json: {"format":"tableclear-run/1","scene":…,"cleared":…,"stop":…,
/// "objects_total":N,"objects_removed":N,"actions":N,"pushes":N,"singulations":N (only when
/// some were made),"grasps":N,"failed_grasps":N,
/// "backtracks":N,"iterations":N,"dropped_from_goal":[…],"fell_off_table":[…],"removed":[…],
/// "arm":{"model","paths_planned","path_failures","unplanned_contacts",
/// "path_planning_ms_median","motion_time_s"} (paths_planned: free-segment planner calls,
/// path_failures: those without a path, path_planning_ms_median: over the iterations that
/// executed an action, the time their reachability checks spent planning paths; motion_time_s:
/// the arm's trajectories' simulated duration, all actions),
/// "timings_s":{"observation":…,"perception":…,"state":…,"planning":…,"reachability":…,
/// "motion_planning":…,"execution_sim":…,"execution_wall":…,"decision_per_iteration":…}},
/// pretty-printed.
std::string summaryJson(const RunResult& run, const RunInfo& info);

/// summary.json's arm.path_planning_ms_median: over the iterations that executed an action,
/// the median of the time their reachability checks spent planning paths (every action
/// proposed, backtracked ones included); 0 with none.
double medianPathPlanningMs(const RunResult& run);

/// `json_text` (one document or JSON lines) with every timing member (above) removed,
/// re-serialised compactly, one document per line.
std::string timingFreeJson(const std::string& json_text);

}  // namespace tableclear::pipeline
