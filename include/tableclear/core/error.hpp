#pragma once
/// \file error.hpp
/// Errors raised at tableclear's input boundaries, and the process exit codes they map to: every
/// error the library raises for bad input is an InputError (InvalidArgument for options and
/// arguments), carrying its exit code.
///
/// Exit codes follow Fast Downward's ranges: 0 done, 1x no solution / partially cleared,
/// 2x limits hit, 3x bad input, 4x internal error. The CLI documents the same table.

#include <stdexcept>
#include <string>

namespace tableclear {

enum class ExitCode : int {
  kOk = 0,
  kNoSolution = 10,        ///< no plan exists (run: nothing actionable is left on the table)
  kNoProgress = 11,        ///< run: the last actions moved nothing
  kIterationLimit = 12,    ///< run: the iteration limit came before a clear table
  kPerceptionFailed = 13,  ///< run: no table in the observation
  kObjectsFell = 14,       ///< run: no object left on the table, but some fell to the floor
  kLimitReached = 20,      ///< a deadline or other limit stopped the work
  kInterrupted = 21,       ///< run, bench: stopped by SIGINT (Ctrl-C) or SIGTERM; output marked so
  kUsage = 30,             ///< bad command line (unknown option, missing argument, bad value)
  kFileNotFound = 31,      ///< an input file does not exist or cannot be read
  kMalformedFile = 32,     ///< an input file is not valid JSON / PDDL / mesh syntax
  kInvalidContent = 33,    ///< well-formed file with a missing key, wrong type or bad value
  kOutputError = 34,       ///< an output file or folder cannot be written
  kInternal = 40,          ///< a bug: an unexpected exception
};

/// Bad input at an API boundary: carries the exit code and a message naming the file, the
/// key (or line) and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(ExitCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ExitCode code() const noexcept { return code_; }

 private:
  ExitCode code_;
};

/// An invalid option or argument given to the library (an options struct's validate(), a name
/// that names nothing, a precondition of a call): exit code kUsage. The one error channel with
/// InputError — a reader that takes the options from a file rethrows it as kInvalidContent with
/// the file's name.
class InvalidArgument : public InputError {
 public:
  explicit InvalidArgument(const std::string& message) : InputError(ExitCode::kUsage, message) {}
};

}  // namespace tableclear
