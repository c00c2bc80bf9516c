#pragma once
/// \file experiment_report.hpp
/// What `tableclear bench` writes from an experiment's rows (pipeline/experiment.hpp):
/// results.csv (one row per run), results.md (the thesis's Table 7.1 per strategy, with the
/// baselines beside the planner) and two SVG line plots.

#include <string>
#include <vector>

#include "tableclear/pipeline/experiment.hpp"

namespace tableclear::report {

/// Header + one line per row, columns: scene, strategy, objects, cleared, actions, pushes,
/// grasps, failed_grasps, backtracks, iterations, fell_off, perception_s, state_s, planning_s,
/// reachability_s, execution_sim_s, wall_s, removed, stop, group (ExperimentRow::group; new
/// columns go at the end).
std::string resultsCsv(const std::vector<pipeline::ExperimentRow>& rows);

/// Describes the experiment at the top of results.md.
struct ExperimentInfo {
  std::string command;     ///< as typed, to reproduce it
  std::string physics;     ///< "mujoco" / "kinematic"
  std::string perception;  ///< "point-cloud" / "ground-truth"
  std::string scenes;      ///< where the scenes came from
  int jobs = 1;
  double wall_s = 0.0;  ///< of the whole bench
};

/// Columns (Table 7.1 layout) or lines (the other tables): the object counts of the rows without
/// a group, ascending, then each group (designed scenes: arrangements in enum order), never
/// mixed into a count. Per column and strategy: completion rate, actions mean ± std (cleared runs,
/// as Table 7.1, and all runs), pushes, grasp success, action efficiency (objects / actions,
/// cleared runs), mean perception / state / planning / reachability / simulated execution time per
/// run, backtracks; then each baseline against the planner on the scenes both cleared, and the runs
/// that did not clear. `strategies` gives the column order.
std::string resultsMarkdown(const std::vector<pipeline::ExperimentRow>& rows,
                            const std::vector<std::string>& strategies, const ExperimentInfo& info);

/// Completion rate (%) versus object count, one line per strategy; rows with a group are left
/// out (they have no place on an object-count axis; results.md has them).
std::string completionSvg(const std::vector<pipeline::ExperimentRow>& rows,
                          const std::vector<std::string>& strategies);
/// Mean number of actions (cleared runs) versus object count, one line per strategy.
std::string actionsSvg(const std::vector<pipeline::ExperimentRow>& rows,
                       const std::vector<std::string>& strategies);

}  // namespace tableclear::report
