#pragma once
/// \file experiment_report.hpp
/// What `tableclear bench` writes from an experiment's rows (pipeline/experiment.hpp):
/// results.csv (one row per run), results.md (the thesis's Table 7.1 per strategy, with the
/// baselines beside the planner) and two SVG line plots.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "tableclear/pipeline/experiment.hpp"

namespace tableclear::report {

/// Header + one line per row, columns: scene, strategy, objects, cleared, actions, pushes,
/// grasps, failed_grasps, backtracks, iterations, fell_off, perception_s, state_s, planning_s,
/// reachability_s, execution_sim_s, wall_s, removed, stop, group (ExperimentRow::group),
/// prediction_s, pushes_predicted, first_actions_changed, faults (the injected faults' spec,
/// "none" without), faults_fired ("grasp_slip:1 dropped_frame:2"; new columns go at the end).
std::string resultsCsv(const std::vector<pipeline::ExperimentRow>& rows);

/// Describes the experiment at the top of results.md.
struct ExperimentInfo {
  std::string command;     ///< as typed, to reproduce it
  std::string physics;     ///< "mujoco" / "kinematic"
  std::string perception;  ///< "point-cloud" / "ground-truth"
  std::string scenes;      ///< where the scenes came from
  int jobs = 1;            ///< worker threads (merged shards: the most any shard had)
  double wall_s = 0.0;     ///< of the whole bench (merged shards: summed over the shards)
  int shards = 1;          ///< > 1: merged from that many shards (`bench merge`)
  /// The bench was interrupted (Ctrl-C): results.md says so first, with the runs it left out.
  bool interrupted = false;
  int not_run = 0;  ///< runs not begun when it was interrupted (rows `not_run`)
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

/// One shard of a bench (`tableclear bench --shard K/N`): its manifest `shard.json`, all that
/// `tableclear bench merge` needs to join the shards into the unsharded run's outputs.
///
/// Why the rows are here and not read back from results.csv: the CSV rounds (times to 0.1 ms,
/// simulated execution to 1 ms), and results.md's means of rounded values can differ in the
/// last digit from the means of the values the unsharded run had. So the rows travel at full
/// precision (JSON numbers round-trip a double exactly), and results.csv, results.md and the
/// plots are made from them by the writers above, as in any run: one source of truth for the
/// rows (ExperimentRow), one writer per output file.
struct ShardManifest {
  int index = 1;  ///< K, 1 ≤ K ≤ count
  int count = 1;  ///< N
  /// Everything that decides the rows (options, scene source and a digest of the scenes), as
  /// key → text: shards merge only when these are equal.
  std::map<std::string, std::string> bench;
  std::size_t cells = 0;                ///< runs of the whole bench (scenes × strategies)
  std::vector<std::string> strategies;  ///< in the bench's order
  /// results.md's header: `command` is the unsharded command without `--out`; jobs and wall_s
  /// are this shard's.
  ExperimentInfo info;
  std::vector<pipeline::ExperimentRow> rows;  ///< this shard's, in grid order
  std::vector<std::size_t> row_cells;         ///< rows[i]'s index in the whole grid
  std::vector<std::string> errors;            ///< runs that threw (ExperimentResult::errors)
};

/// `shard.json` (format "tableclear-bench-shard/1"), rows at full precision.
std::string shardJson(const ShardManifest& shard);

/// Reads what shardJson wrote. `path` names the file in messages.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent (another format, a missing key
///   or a value of the wrong type, a cell or shard number out of range).
ShardManifest shardFromJson(const std::string& text, const std::string& path);

}  // namespace tableclear::report
