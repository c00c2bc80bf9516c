#pragma once
// What `tableclear bench` and `tableclear bench merge` share: the output files of a bench and
// its summary lines, and the merge subcommand's registration.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/report/experiment_report.hpp"

namespace tableclear::cli {

/// results.csv, results.md, completion.svg and actions.svg of `rows` into the folder `out_dir`
/// (which exists), each written atomically.
void writeBenchResults(const std::string& out_dir, const std::vector<pipeline::ExperimentRow>& rows,
                       const std::vector<std::string>& strategies,
                       const report::ExperimentInfo& info);

/// One line per strategy on stdout: scenes cleared with every object in the bin, objects on the
/// floor.
void printBenchTally(const std::vector<pipeline::ExperimentRow>& rows,
                     const std::vector<std::string>& strategies);

/// Registers `merge` as a subcommand of `bench` (bench_merge.cpp) and returns what runs it.
Command addBenchMergeCommand(CLI::App& bench);

}  // namespace tableclear::cli
