#pragma once
// What `tableclear bench` writes: results.csv (one row per run), results.md (the thesis's
// Table 7.1 per strategy, with the baselines beside the planner) and two SVG line plots.

#include <string>
#include <vector>

namespace tableclear::cli {

/// One run of one strategy on one scene. Times are sums over the run's iterations, in seconds.
struct BenchRow {
  std::string scene;
  std::string strategy;
  int objects = 0;  ///< in the scene at the start
  bool cleared = false;
  int actions = 0;
  int pushes = 0;
  int grasps = 0;
  int failed_grasps = 0;
  int backtracks = 0;
  int iterations = 0;
  int fell_off = 0;  ///< objects that left the table, not into the bin
  double perception_s = 0.0;  ///< observation (rendering) + segmentation
  double state_s = 0.0;
  double planning_s = 0.0;
  double reachability_s = 0.0;
  double execution_sim_s = 0.0;  ///< simulated time of the actions
  double wall_s = 0.0;           ///< the whole run
  int removed = 0;               ///< objects that ended in the bin
  std::string stop;              ///< the loop's stop reason, or "error: …"
};

/// Header + one line per row, columns: scene, strategy, objects, cleared, actions, pushes,
/// grasps, failed_grasps, backtracks, iterations, fell_off, perception_s, state_s, planning_s,
/// reachability_s, execution_sim_s, wall_s, removed, stop.
std::string resultsCsv(const std::vector<BenchRow>& rows);

/// Describes the experiment at the top of results.md.
struct BenchInfo {
  std::string command;      ///< as typed, to reproduce it
  std::string physics;      ///< "mujoco" / "kinematic"
  std::string perception;   ///< "point-cloud" / "ground-truth"
  std::string scenes;       ///< where the scenes came from
  int jobs = 1;
  double wall_s = 0.0;      ///< of the whole bench
};

/// Per object count and strategy: completion rate, actions mean ± std (cleared runs, as Table
/// 7.1, and all runs), pushes, grasp success, action efficiency (objects / actions, cleared runs),
/// mean perception / state / planning / reachability / simulated execution time per run,
/// backtracks; then each baseline against the planner on the scenes both cleared, and the runs
/// that did not clear. `strategies` gives the column order.
std::string resultsMarkdown(const std::vector<BenchRow>& rows, const std::vector<std::string>& strategies,
                            const BenchInfo& info);

/// Completion rate (%) versus object count, one line per strategy.
std::string completionSvg(const std::vector<BenchRow>& rows, const std::vector<std::string>& strategies);
/// Mean number of actions (cleared runs) versus object count, one line per strategy.
std::string actionsSvg(const std::vector<BenchRow>& rows, const std::vector<std::string>& strategies);

}  // namespace tableclear::cli
