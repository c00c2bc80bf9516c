#include "tableclear/symbolic/fast_downward.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/pddl.hpp"

extern char** environ;

namespace tableclear::symbolic {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Fast Downward's driver exit codes (driver/returncodes.py) that mean "no plan exists or none
// was found by a search that has finished": not an error of ours or of the planner.
constexpr int kTranslateUnsolvable = 10;
constexpr int kSearchUnsolvable = 11;
constexpr int kSearchUnsolvedIncomplete = 12;
constexpr size_t kLogTailLines = 10;

std::string toLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    throw InputError(ExitCode::kOutputError, "cannot write '" + path.string() + "'");
  }
}

// The last kLogTailLines non-empty lines, for error messages: the planner's own diagnosis is
// nearly always at the end of its output.
std::string logTail(const fs::path& log) {
  std::ifstream in(log);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    if (trim(line).empty()) continue;
    tail.push_back(line);
    if (tail.size() > kLogTailLines) tail.pop_front();
  }
  if (tail.empty()) return "\n  (no output)";
  std::string out;
  for (const std::string& line : tail) out += "\n  " + line;
  return out;
}

// The last "Expanded N state(s)." / "Generated N state(s)." count in the log; 0 if absent.
std::int64_t lastCount(const std::string& log, const std::string& word) {
  std::int64_t value = 0;
  const std::string key = word + " ";
  for (size_t at = log.find(key); at != std::string::npos; at = log.find(key, at + 1)) {
    size_t i = at + key.size();
    size_t j = i;
    while (j < log.size() && std::isdigit(static_cast<unsigned char>(log[j]))) ++j;
    if (j > i && j - i < 19 && log.compare(j, 6, " state") == 0) {
      value = std::stoll(log.substr(i, j - i));
    }
  }
  return value;
}

// The executable as an absolute path: the child runs in the work folder, so a relative path
// would otherwise name another file there. A name without '/' is looked up on PATH, as a shell
// would.
std::string resolveExecutable(const std::string& executable) {
  if (executable.empty()) {
    throw InputError(ExitCode::kFileNotFound, "no Fast Downward executable given");
  }
  std::vector<fs::path> candidates;
  if (executable.find('/') != std::string::npos) {
    candidates.push_back(fs::absolute(executable));
  } else if (const char* path = std::getenv("PATH")) {
    std::istringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');) {
      candidates.push_back(fs::absolute(fs::path(dir.empty() ? "." : dir) / executable));
    }
  }
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec) && ::access(c.c_str(), X_OK) == 0) return c.string();
  }
  std::error_code ec;
  const bool exists = !candidates.empty() && fs::exists(candidates.front(), ec);
  throw InputError(ExitCode::kFileNotFound, "Fast Downward executable '" + executable + "' " +
                                                (executable.find('/') == std::string::npos
                                                     ? "is not an executable file on PATH"
                                                 : exists ? "is not an executable file"
                                                          : "does not exist"));
}

// The work folder: the caller's (kept), or a fresh temporary one removed on every way out.
class WorkDir {
 public:
  explicit WorkDir(const std::string& requested) {
    if (!requested.empty()) {
      path_ = fs::absolute(requested);
      std::error_code ec;
      fs::create_directories(path_, ec);
      if (!fs::is_directory(path_, ec)) {
        throw InputError(ExitCode::kOutputError,
                         "cannot create the Fast Downward work folder '" + requested + "'");
      }
      return;
    }
    std::string pattern = (fs::temp_directory_path() / "tableclear-fd-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw InputError(ExitCode::kOutputError, "cannot create a temporary folder from '" + pattern +
                                                   "': " + std::strerror(errno));
    }
    path_ = pattern;
    temporary_ = true;
  }
  ~WorkDir() {
    if (!temporary_) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;

  const fs::path& path() const { return path_; }
  bool temporary() const { return temporary_; }

 private:
  fs::path path_;
  bool temporary_ = false;
};

// Starts argv[0] in its own process group (so that a kill reaches the translator and search
// processes that fast-downward.py starts, not only the driver), with cwd = `dir`, stdin from
// /dev/null and stdout + stderr into `log`.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& dir, const fs::path& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    // The executable was checked just before, so this is an exec failure such as a script
    // without a '#!' line, or a folder that vanished.
    throw InputError(rc == ENOENT || rc == EACCES || rc == ENOEXEC ? ExitCode::kFileNotFound
                                                                   : ExitCode::kInternal,
                     "cannot run Fast Downward '" + argv[0] + "': " + std::strerror(rc));
  }
  return pid;
}

// Waits for `pid` until `deadline`; kills its whole process group when the deadline passes.
// Returns the wait status, or nullopt on timeout.
std::optional<int> waitUntil(pid_t pid, Clock::time_point deadline) {
  auto poll = std::chrono::milliseconds(1);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) {
      throw InputError(ExitCode::kInternal,
                       std::string("waitpid on Fast Downward failed: ") + std::strerror(errno));
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      // The leader is not reaped yet, so the group id cannot have been reused.
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return std::nullopt;
    }
    // Short first polls keep quick runs quick; the cap keeps a long search from costing a core.
    std::this_thread::sleep_for(std::min<Clock::duration>(poll, deadline - now));
    poll = std::min(poll * 2, std::chrono::milliseconds(20));
  }
}

}  // namespace

std::vector<std::string> fastDownwardCommand(const FastDownwardOptions& options,
                                             const std::string& domain_path,
                                             const std::string& problem_path) {
  return {options.executable, domain_path, problem_path, "--search", options.search};
}

std::vector<Action> parseSasPlan(const std::string& text, const State& state,
                                 const std::string& source, int* reported_cost) {
  if (reported_cost != nullptr) *reported_cost = -1;
  std::map<std::string, ObjectId> objects;  // lower-cased PDDL name -> object
  const std::vector<std::string> names = pddlObjectNames(state);
  for (size_t i = 0; i < names.size(); ++i) objects[toLower(names[i])] = static_cast<ObjectId>(i);

  std::vector<Action> plan;
  std::istringstream in(text);
  int line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    const auto fail = [&](ExitCode code, const std::string& what) {
      throw InputError(code, source + ":" + std::to_string(line_no) + ": " + what);
    };
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line[0] == ';') {
      // Fast Downward ends the plan with "; cost = N (general cost)" or "(unit cost)".
      const std::string body = trim(line.substr(1));
      if (body.rfind("cost", 0) != 0) continue;
      const std::string rest = trim(body.substr(4));
      if (rest.empty() || rest[0] != '=') continue;
      const std::string value = trim(rest.substr(1));
      size_t digits = 0;
      while (digits < value.size() && std::isdigit(static_cast<unsigned char>(value[digits]))) {
        ++digits;
      }
      if (digits == 0 || digits > 9) fail(ExitCode::kMalformedFile, "unreadable cost comment");
      if (reported_cost != nullptr) *reported_cost = std::stoi(value.substr(0, digits));
      continue;
    }
    if (line[0] != '(' || line.back() != ')') {
      fail(ExitCode::kMalformedFile,
           "unexpected '" + line + "', expected an action '(name args...)' or a '; comment'");
    }
    const std::string inner = line.substr(1, line.size() - 2);
    if (inner.find_first_of("();") != std::string::npos) {
      fail(ExitCode::kMalformedFile, "unexpected '" + line + "', expected one action per line");
    }
    std::istringstream words(inner);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    if (tokens.empty()) fail(ExitCode::kMalformedFile, "empty action '()'");

    const std::string head = toLower(tokens[0]);
    std::string object;  // as written, for messages
    std::string dir_name;
    Action::Kind kind = Action::Kind::kGrasp;
    if (tokens.size() == 1) {  // the thesis's grounded names (Listing 3.1)
      const bool grasp = head.rfind("grasp-", 0) == 0;
      const bool push = head.rfind("push-", 0) == 0;
      if (!grasp && !push) {
        fail(ExitCode::kMalformedFile,
             "unknown action '" + tokens[0] + "', expected grasp or push");
      }
      kind = grasp ? Action::Kind::kGrasp : Action::Kind::kPush;
      object = tokens[0].substr(grasp ? 6 : 5);
      if (push) {
        // Object names may contain '-': the direction is what follows the last one.
        const size_t dash = object.rfind('-');
        if (dash == std::string::npos) {
          fail(ExitCode::kMalformedFile, "action '" + tokens[0] + "' names no direction");
        }
        dir_name = object.substr(dash + 1);
        object.resize(dash);
      }
    } else if (head == "grasp" || head == "push" || head == "singulate") {
      kind = head == "grasp"       ? Action::Kind::kGrasp
             : head == "singulate" ? Action::Kind::kSingulate
                                   : Action::Kind::kPush;
      const size_t want = kind == Action::Kind::kPush ? 3 : 2;
      if (tokens.size() != want) {
        fail(ExitCode::kMalformedFile, "'" + head + "' takes " + std::to_string(want - 1) +
                                           " argument" + (want == 2 ? "" : "s") + ", got " +
                                           std::to_string(tokens.size() - 1));
      }
      object = tokens[1];
      if (kind == Action::Kind::kPush) dir_name = tokens[2];
    } else {
      fail(ExitCode::kMalformedFile,
           "unknown action '" + tokens[0] + "', expected grasp, push or singulate");
    }
    const auto it = objects.find(toLower(object));
    if (it == objects.end()) fail(ExitCode::kInvalidContent, "unknown object '" + object + "'");
    if (kind == Action::Kind::kGrasp) {
      plan.push_back(Action::grasp(it->second));
      continue;
    }
    if (kind == Action::Kind::kSingulate) {
      plan.push_back(Action::singulate(it->second));
      continue;
    }
    const DirectionId d = directionFromName(dir_name);
    if (d < 0) {
      fail(ExitCode::kInvalidContent,
           "unknown direction '" + dir_name + "', expected dir1 ... dir4");
    }
    plan.push_back(Action::push(it->second, d));
  }
  return plan;
}

PlanResult planWithFastDownward(const State& state, const FastDownwardOptions& options) {
  if (options.timeout.count() <= 0) {
    throw InvalidArgument("FastDownwardOptions::timeout must be positive, got " +
                          std::to_string(options.timeout.count()) + " ms");
  }
  if (options.search.empty()) {
    throw InvalidArgument("FastDownwardOptions::search is empty");
  }
  FastDownwardOptions resolved = options;
  resolved.executable = resolveExecutable(options.executable);
  const std::string problem_text = writeProblem(state);  // validates the state

  const auto start = Clock::now();
  WorkDir dir(options.work_dir);
  const fs::path domain_path = dir.path() / "domain.pddl";
  const fs::path problem_path = dir.path() / "problem.pddl";
  const fs::path plan_path = dir.path() / "sas_plan";
  const fs::path log_path = dir.path() / "fd.log";
  writeFile(domain_path, writeDomain());
  writeFile(problem_path, problem_text);
  std::error_code ec;
  fs::remove(plan_path, ec);  // a plan left by an earlier run must not be read as this one's

  const pid_t pid =
      spawn(fastDownwardCommand(resolved, domain_path.string(), problem_path.string()), dir.path(),
            log_path);
  const std::optional<int> status = waitUntil(pid, start + options.timeout);

  PlanResult result;
  result.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  const std::string log = readFile(log_path);
  result.expanded = lastCount(log, "Expanded");
  result.generated = lastCount(log, "Generated");
  // The log is gone with a temporary folder, so errors carry its tail rather than its path.
  const std::string where = dir.temporary() ? "" : " (log: " + log_path.string() + ")";
  const auto failure = [&](const std::string& what) {
    return InputError(ExitCode::kInternal,
                      "Fast Downward " + what + where + "; last output lines:" + logTail(log_path));
  };

  if (!status) {
    result.status = PlanStatus::kTimeout;
    result.message =
        "Fast Downward ran past " + std::to_string(options.timeout.count()) + " ms and was killed";
    return result;
  }
  if (WIFSIGNALED(*status)) {
    throw failure("was killed by signal " + std::to_string(WTERMSIG(*status)));
  }
  const int code = WEXITSTATUS(*status);
  if (code == kTranslateUnsolvable || code == kSearchUnsolvable ||
      code == kSearchUnsolvedIncomplete) {
    result.status = PlanStatus::kUnsolvable;
    result.message = std::string("Fast Downward found no plan (exit ") + std::to_string(code) +
                     ": " +
                     (code == kTranslateUnsolvable ? "TRANSLATE_UNSOLVABLE"
                      : code == kSearchUnsolvable  ? "SEARCH_UNSOLVABLE"
                                                   : "SEARCH_UNSOLVED_INCOMPLETE") +
                     ")";
    return result;
  }
  if (code != 0) throw failure("failed with exit code " + std::to_string(code));
  if (!fs::is_regular_file(plan_path, ec)) throw failure("exited 0 but wrote no sas_plan");

  // From here a failure is Fast Downward disagreeing with our reading of our own PDDL: a bug on
  // one side or the other, not bad input, hence kInternal.
  int reported = -1;
  try {
    result.plan = parseSasPlan(readFile(plan_path), state, plan_path.string(), &reported);
  } catch (const InputError& e) {
    throw failure(std::string("wrote a plan tableclear cannot read: ") + e.what());
  }
  std::string why;
  if (!validatePlan(state, result.plan, &why)) {
    throw failure("returned a plan that is invalid under tableclear's semantics: " + why);
  }
  result.cost = 0;
  for (const Action& a : result.plan) result.cost += actionCost(a, state);
  if (reported >= 0 && reported != result.cost) {
    throw failure("reports plan cost " + std::to_string(reported) + ", tableclear computes " +
                  std::to_string(result.cost));
  }
  result.status = PlanStatus::kSolved;
  return result;
}

}  // namespace tableclear::symbolic
