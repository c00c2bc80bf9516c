// `tableclear bench merge DIR... --out DIR`: joins the shards of one bench (`bench --shard K/N`,
// e.g. a Slurm job array: scripts/slurm_bench.sh) into the outputs the unsharded run gives:
// results.csv, results.md, the plots and runs/. The rows come from each shard's shard.json
// (full precision; report::ShardManifest says why not from results.csv) and are put back in
// the grid's order by their cell index, so every output is the unsharded one, timings aside.
//
// Everything is read and checked before anything is written: shards of different benches,
// a shard given twice or missing, a folder that is no shard are refused with nothing written.

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "bench.hpp"
#include "progress.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"

namespace tableclear::cli {
namespace {

namespace fs = std::filesystem;

struct MergeArgs {
  std::vector<std::string> shard_dirs;
  std::string out_dir;
  bool quiet = false;
};

struct Shard {
  std::string dir;
  report::ShardManifest manifest;
};

Shard readShard(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(ExitCode::kFileNotFound, dir + ": not a folder");
  const fs::path manifest = fs::path(dir) / "shard.json";
  if (!fs::exists(manifest)) {
    throw InputError(ExitCode::kFileNotFound,
                     dir +
                         " is not a bench shard: it has no shard.json (written by `tableclear "
                         "bench --shard K/N`)");
  }
  return {dir, report::shardFromJson(readTextFile(manifest.string()), manifest.string())};
}

/// \throws InputError (kInvalidContent) unless `b` is a shard of the bench `a` is a shard of,
///   naming every setting in which they differ. The command lines may differ in --jobs (it
///   decides no row); results.md shows the first shard's.
void requireSameBench(const Shard& a, const Shard& b) {
  const report::ShardManifest &x = a.manifest, &y = b.manifest;
  std::map<std::string, std::pair<std::string, std::string>> differ;
  if (x.count != y.count)
    differ["the number of shards N"] = {std::to_string(x.count), std::to_string(y.count)};
  std::map<std::string, std::string> keys = x.bench;
  keys.insert(y.bench.begin(), y.bench.end());
  for (const auto& [key, unused] : keys) {
    const auto in_x = x.bench.find(key), in_y = y.bench.find(key);
    const std::string vx = in_x == x.bench.end() ? "(none)" : in_x->second;
    const std::string vy = in_y == y.bench.end() ? "(none)" : in_y->second;
    if (vx != vy) differ[key] = {vx, vy};
  }
  if (x.cells != y.cells)
    differ["the number of runs"] = {std::to_string(x.cells), std::to_string(y.cells)};
  if (differ.empty()) return;
  std::string what;
  for (const auto& [key, values] : differ)
    what += fmt::format("{}{} ('{}' vs '{}')", what.empty() ? "" : ", ", key, values.first,
                        values.second);
  throw InputError(
      ExitCode::kInvalidContent,
      fmt::format("shards of different benches: {} and {} differ in {}", a.dir, b.dir, what));
}

/// \throws InputError (kUsage) unless `shards` are shards 1 … N of one bench, each once.
void requireEveryShardOnce(const std::vector<Shard>& shards) {
  const int n = shards.front().manifest.count;
  std::map<int, std::string> seen;
  for (const Shard& s : shards) {
    const auto [it, fresh] = seen.emplace(s.manifest.index, s.dir);
    if (!fresh) {
      throw InputError(ExitCode::kUsage, fmt::format("shard {}/{} is given twice: {} and {}",
                                                     s.manifest.index, n, it->second, s.dir));
    }
  }
  std::string missing;
  for (int k = 1; k <= n; ++k) {
    if (!seen.count(k)) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, n);
  }
  if (!missing.empty()) {
    throw InputError(
        ExitCode::kUsage,
        fmt::format("missing shard{} {} (given {} of {})",
                    missing.find(',') == std::string::npos ? "" : "s", missing, shards.size(), n));
  }
}

/// The rows of all shards in the grid's order. \throws InputError (kInvalidContent) when a
/// shard lacks rows of its cells (a shard.json cut short or edited).
std::vector<pipeline::ExperimentRow> mergedRows(const std::vector<Shard>& shards) {
  const std::size_t cells = shards.front().manifest.cells;
  std::vector<std::optional<pipeline::ExperimentRow>> grid(cells);
  for (const Shard& s : shards) {
    const report::ShardManifest& m = s.manifest;
    const std::size_t expected = pipeline::shardCells(cells, m.index, m.count).size();
    if (m.rows.size() != expected) {
      throw InputError(ExitCode::kInvalidContent,
                       fmt::format("{}: shard {}/{} of {} runs should hold {} rows, it holds {}",
                                   s.dir, m.index, m.count, cells, expected, m.rows.size()));
    }
    for (std::size_t i = 0; i < m.rows.size(); ++i) {
      if (grid[m.row_cells[i]]) {
        throw InputError(ExitCode::kInvalidContent,
                         fmt::format("{}: cell {} appears twice", s.dir, m.row_cells[i]));
      }
      grid[m.row_cells[i]] = m.rows[i];
    }
  }
  std::vector<pipeline::ExperimentRow> rows;
  for (auto& r : grid) rows.push_back(std::move(*r));  // every cell is filled: counted above
  return rows;
}

bool sameFolder(const std::string& a, const std::string& b) {
  std::error_code ec1, ec2;
  return fs::weakly_canonical(a, ec1) == fs::weakly_canonical(b, ec2) && !ec1 && !ec2;
}

int runMerge(const MergeArgs& args) {
  std::vector<Shard> shards;
  for (const std::string& dir : args.shard_dirs) {
    if (sameFolder(dir, args.out_dir))
      throw InputError(ExitCode::kUsage, "--out " + args.out_dir + " is one of the shards");
    shards.push_back(readShard(dir));
  }
  for (std::size_t i = 1; i < shards.size(); ++i) requireSameBench(shards.front(), shards[i]);
  requireEveryShardOnce(shards);
  std::sort(shards.begin(), shards.end(),
            [](const Shard& a, const Shard& b) { return a.manifest.index < b.manifest.index; });
  const std::vector<pipeline::ExperimentRow> rows = mergedRows(shards);

  report::ExperimentInfo info = shards.front().manifest.info;
  info.command += " --out " + args.out_dir;
  info.shards = shards.front().manifest.count;
  info.jobs = 0;
  info.wall_s = 0.0;
  std::vector<std::string> errors;
  for (const Shard& s : shards) {
    info.jobs = std::max(info.jobs, s.manifest.info.jobs);
    info.wall_s += s.manifest.info.wall_s;
    errors.insert(errors.end(), s.manifest.errors.begin(), s.manifest.errors.end());
  }

  const fs::path out(args.out_dir);
  std::error_code ec;
  // Removed again, with its parents this command made, if the merge fails before writing.
  const OutputFolder out_folder((out / "runs").string());
  for (const Shard& s : shards) {  // each run's trace and summary, as the unsharded run has them
    const fs::path runs = fs::path(s.dir) / "runs";
    if (!fs::is_directory(runs)) continue;
    fs::copy(runs, out / "runs", fs::copy_options::recursive | fs::copy_options::overwrite_existing,
             ec);
    if (ec) {
      throw InputError(ExitCode::kOutputError, "cannot copy " + runs.string() + " into " +
                                                   args.out_dir + ": " + ec.message());
    }
  }
  const std::vector<std::string>& strategies = shards.front().manifest.strategies;
  writeBenchResults(out.string(), rows, strategies, info);

  for (const auto& e : errors) fmt::print(stderr, "tableclear: internal error in run {}\n", e);
  if (!args.quiet) {
    printBenchTally(rows, strategies);
    fmt::print(
        "{} runs from {} shards ({} of run time summed); wrote {}, results.md, "
        "completion.svg, actions.svg and runs/\n",
        rows.size(), shards.size(), duration(info.wall_s), (out / "results.csv").string());
  }
  return errors.empty() ? static_cast<int>(ExitCode::kOk) : static_cast<int>(ExitCode::kInternal);
}

}  // namespace

Command addBenchMergeCommand(CLI::App& bench) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "merge",
      "Join the shards of one bench (bench --shard K/N, each in its folder) into the results one "
      "unsharded run writes: results.csv, results.md, completion.svg, actions.svg, runs/");
  cmd->add_option("shards", args->shard_dirs, "the shards' output folders (each with shard.json)")
      ->required();
  cmd->add_option("--out", args->out_dir, "output folder (not one of the shards)")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "no summary");
  return [args] { return runMerge(*args); };
}

}  // namespace tableclear::cli
