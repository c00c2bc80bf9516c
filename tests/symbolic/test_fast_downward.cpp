// The Fast Downward adapter, run against fake executables (small shell scripts) that behave like
// fast-downward.py in one way each: the real planner is not needed.

#include "tableclear/symbolic/fast_downward.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/pddl.hpp"
#include "temp_dir.hpp"

namespace tableclear::symbolic {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

// Listing 3.2's five objects o0 ... o4 (facts do not matter for parsing).
State fiveObjects() {
  State s;
  for (int i = 0; i < 5; ++i) {
    ObjectInfo info;
    info.name = "o" + std::to_string(i);
    s.objects.push_back(info);
  }
  return s;
}

TEST(FastDownwardCommand, Argv) {
  FastDownwardOptions options;
  options.executable = "/opt/downward/fast-downward.py";
  EXPECT_EQ(fastDownwardCommand(options, "/w/domain.pddl", "/w/problem.pddl"),
            (std::vector<std::string>{"/opt/downward/fast-downward.py", "/w/domain.pddl",
                                      "/w/problem.pddl", "--search", "astar(blind())"}));
  options.search = "astar(lmcut())";
  EXPECT_EQ(fastDownwardCommand(options, "d", "p").back(), "astar(lmcut())");
}

TEST(ParseSasPlan, LiftedAndGroundedNames) {
  const State s = fiveObjects();
  // As Fast Downward writes it for tableclear's lifted domain.
  int cost = 0;
  const std::vector<Action> lifted = parseSasPlan(
      "(push o1 dir3)\n(grasp o0)\n(grasp o1)\n; cost = 4 (general cost)\n", s, "sas_plan", &cost);
  const std::vector<Action> expected = {Action::push(1, 2), Action::grasp(0), Action::grasp(1)};
  EXPECT_EQ(lifted, expected);
  EXPECT_EQ(cost, 4);
  // The thesis's grounded names, mixed case, comments, blank lines and CRLF.
  const std::vector<Action> grounded = parseSasPlan(
      "; found by astar\r\n\r\n  (PUSH-O1-Dir3)\r\n(grasp-o0)  \r\n; note\r\n(Grasp O1)\r\n"
      "; cost = 12 (unit cost)\r\n",
      s, "sas_plan", &cost);
  EXPECT_EQ(grounded, expected);
  EXPECT_EQ(cost, 12);
  // No cost comment, and an empty plan.
  EXPECT_EQ(parseSasPlan("(grasp o4)\n", s, "sas_plan", &cost),
            (std::vector<Action>{Action::grasp(4)}));
  EXPECT_EQ(cost, -1);
  EXPECT_TRUE(parseSasPlan("; cost = 0 (unit cost)\n", s, "sas_plan", &cost).empty());
  EXPECT_EQ(cost, 0);
  EXPECT_TRUE(parseSasPlan("", s, "sas_plan").empty());
  // The singulation push (issue 17).
  EXPECT_EQ(parseSasPlan("(singulate o2)\n(Grasp o2)\n", s, "sas_plan"),
            (std::vector<Action>{Action::singulate(2), Action::grasp(2)}));
}

TEST(ParseSasPlan, NamesWithDashesAndRenamedObjects) {
  State s;
  s.objects.resize(2);
  s.objects[0].name = "red-cup";
  s.objects[1].name = "box";
  EXPECT_EQ(parseSasPlan("(push-red-cup-dir4)\n(grasp-RED-CUP)\n(push red-cup dir1)\n", s, "p"),
            (std::vector<Action>{Action::push(0, 3), Action::grasp(0), Action::push(0, 0)}));
  // A name that is not a PDDL name is o0, o1, ... in the PDDL, and so in the plan.
  s.objects[0].name = "red cup";
  EXPECT_EQ(parseSasPlan("(grasp o0)\n(push-o1-dir2)\n", s, "p"),
            (std::vector<Action>{Action::grasp(0), Action::push(1, 1)}));
}

TEST(ParseSasPlan, ErrorsNameTheLine) {
  struct Case {
    std::string bad_line;
    ExitCode code;
    std::string contains;
  };
  const ExitCode kM = ExitCode::kMalformedFile;
  const ExitCode kI = ExitCode::kInvalidContent;
  const std::vector<Case> cases = {
      {"grasp o0", kM, "expected an action"},
      {"(grasp o0", kM, "expected an action"},
      {"()", kM, "empty action"},
      {"(grasp o0) (grasp o1)", kM, "one action per line"},
      {"(fly o0)", kM, "unknown action 'fly'"},
      {"(fly-o0)", kM, "unknown action 'fly-o0'"},
      {"(push o1)", kM, "'push' takes 2 arguments, got 1"},
      {"(grasp o1 o2)", kM, "'grasp' takes 1 argument, got 2"},
      {"(singulate o1 dir1)", kM, "'singulate' takes 1 argument, got 2"},
      {"(singulate o9)", kI, "unknown object 'o9'"},
      {"(push-o1)", kM, "names no direction"},
      {"; cost = many", kM, "unreadable cost comment"},
      {"(grasp o9)", kI, "unknown object 'o9'"},
      {"(grasp-o9)", kI, "unknown object 'o9'"},
      {"(push o1 dir7)", kI, "unknown direction 'dir7'"},
      {"(push-o1-north)", kI, "unknown direction 'north'"},
      {"(push o1 o2)", kI, "unknown direction 'o2'"},
  };
  for (const Case& c : cases) {
    const std::string text = "; plan\n(grasp o0)\n" + c.bad_line + "\n(grasp o1)\n";
    try {
      parseSasPlan(text, fiveObjects(), "run/sas_plan");
      ADD_FAILURE() << "accepted " << c.bad_line;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.code(), c.code) << message;
      EXPECT_EQ(message.rfind("run/sas_plan:3: ", 0), 0u) << message;
      EXPECT_NE(message.find(c.contains), std::string::npos)
          << "expected '" << c.contains << "' in: " << message;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// planWithFastDownward against fake planners.

// a, b; b blocks a's grasp; push(a, dir1) costs 3. A valid plan: push a, grasp a, grasp b (5).
State blockedPair() {
  State s;
  s.objects.resize(2);
  s.objects[0].name = "a";
  s.objects[1].name = "b";
  s.objects[0].push_cost[0] = 3;
  s.block_grasp = {{1, 0}};
  return s;
}

// Writes an executable /bin/sh script and returns its path.
std::string writeScript(const test::TempDir& dir, const std::string& name,
                        const std::string& body) {
  const std::string path = dir.file(name);
  std::ofstream(path) << "#!/bin/sh\n" << body;
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return path;
}

// A fake that records its arguments and cwd in the work folder, checks it was given the two
// PDDL files, writes `plan` as ./sas_plan and exits 0.
std::string fakeSolver(const test::TempDir& dir, const std::string& plan) {
  return writeScript(dir, "fake-fd.sh",
                     "printf '%s\\n' \"$@\" > args.txt\n"
                     "pwd > cwd.txt\n"
                     "test -s \"$1\" && test -s \"$2\" || exit 99\n"
                     "echo 'Solution found!'\n"
                     "echo '[t=0.01s, 9000 KB] Expanded 7 state(s).'\n"
                     "echo '[t=0.01s, 9000 KB] Generated 19 state(s).'\n"
                     "cat > sas_plan <<'EOF'\n" +
                         plan + "EOF\nexit 0\n");
}

FastDownwardOptions optionsFor(const std::string& executable, const std::string& work_dir) {
  FastDownwardOptions options;
  options.executable = executable;
  options.work_dir = work_dir;
  options.timeout = std::chrono::seconds(5);
  return options;
}

InputError planError(const State& state, const FastDownwardOptions& options) {
  try {
    planWithFastDownward(state, options);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "planWithFastDownward did not throw";
  return InputError(ExitCode::kOk, "");
}

TEST(PlanWithFastDownward, SolvedPlanIsReturnedAndChecked) {
  test::TempDir dir;
  const std::string work = dir.file("work");
  const std::string exe =
      fakeSolver(dir, "(push a dir1)\n(grasp a)\n(grasp b)\n; cost = 5 (general cost)\n");
  const PlanResult r = planWithFastDownward(blockedPair(), optionsFor(exe, work));
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.plan, (std::vector<Action>{Action::push(0, 0), Action::grasp(0), Action::grasp(1)}));
  EXPECT_EQ(r.cost, 5);
  EXPECT_EQ(r.expanded, 7);
  EXPECT_EQ(r.generated, 19);
  // It ran in the work folder with the documented argv, on the PDDL tableclear writes.
  EXPECT_EQ(readText(fs::path(work) / "cwd.txt"), fs::canonical(work).string() + "\n");
  const std::string domain = (fs::absolute(work) / "domain.pddl").string();
  const std::string problem = (fs::absolute(work) / "problem.pddl").string();
  EXPECT_EQ(readText(fs::path(work) / "args.txt"),
            domain + "\n" + problem + "\n--search\nastar(blind())\n");
  EXPECT_EQ(readText(domain), writeDomain());
  EXPECT_EQ(readText(problem), writeProblem(blockedPair()));
  EXPECT_NE(readText(fs::path(work) / "fd.log").find("Solution found!"), std::string::npos);
}

TEST(PlanWithFastDownward, TemporaryFolderIsRemoved) {
  test::TempDir dir;
  // The fake tells us where it ran, outside its own folder.
  const std::string record = dir.file("where.txt");
  const std::string exe = writeScript(dir, "fake-fd.sh",
                                      "pwd > '" + record +
                                          "'\nprintf '(grasp b)\\n(push a dir1)\\n(grasp a)\\n' "
                                          "> sas_plan\n");
  const PlanResult r = planWithFastDownward(blockedPair(), optionsFor(exe, ""));
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.cost, 5);  // no cost comment: computed only
  std::string where = readText(record);
  ASSERT_FALSE(where.empty());
  where.pop_back();
  EXPECT_NE(where.find("tableclear-fd-"), std::string::npos) << where;
  EXPECT_FALSE(fs::exists(where)) << where;
}

TEST(PlanWithFastDownward, UnsolvableExitCodes) {
  test::TempDir dir;
  for (int code : {10, 11, 12}) {
    const std::string exe = writeScript(dir, "fake-" + std::to_string(code) + ".sh",
                                        "echo 'Completely explored state space -- no solution!'\n"
                                        "exit " +
                                            std::to_string(code) + "\n");
    const PlanResult r = planWithFastDownward(blockedPair(), optionsFor(exe, dir.file("w")));
    EXPECT_EQ(r.status, PlanStatus::kUnsolvable) << code;
    EXPECT_TRUE(r.plan.empty());
    EXPECT_NE(r.message.find("exit " + std::to_string(code)), std::string::npos) << r.message;
  }
}

bool processGone(pid_t pid) {
  if (::kill(pid, 0) != 0) return true;
  // A zombie whose parent was killed is dead even if nobody has reaped it yet.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const size_t paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] == 'Z';
}

TEST(PlanWithFastDownward, TimeoutKillsThePlannerAndItsChildren) {
  test::TempDir dir;
  const std::string child_pid = dir.file("child.pid");
  // Like fast-downward.py, the script runs its real work in a child process.
  const std::string exe =
      writeScript(dir, "fake-slow.sh", "sleep 30 &\necho $! > '" + child_pid + "'\nwait\n");
  FastDownwardOptions options = optionsFor(exe, dir.file("w"));
  options.timeout = std::chrono::milliseconds(300);
  const PlanResult r = planWithFastDownward(blockedPair(), options);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_GE(r.time_ms, 300.0);
  EXPECT_NE(r.message.find("300 ms"), std::string::npos) << r.message;
  const pid_t pid = static_cast<pid_t>(std::stol(readText(child_pid)));
  bool gone = false;
  for (int i = 0; i < 100 && !(gone = processGone(pid)); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "the planner's child " << pid << " survived the timeout";
}

TEST(PlanWithFastDownward, FailureCarriesTheLastLogLines) {
  test::TempDir dir;
  const std::string exe =
      writeScript(dir, "fake-fail.sh",
                  "i=1\nwhile [ $i -le 15 ]; do echo \"out-$i\"; i=$((i+1)); done\n"
                  "echo 'Error: something broke' >&2\nexit 3\n");
  for (const std::string& work : {dir.file("w"), std::string()}) {
    const InputError e = planError(blockedPair(), optionsFor(exe, work));
    const std::string message = e.what();
    EXPECT_EQ(e.code(), ExitCode::kInternal) << message;
    EXPECT_NE(message.find("exit code 3"), std::string::npos) << message;
    EXPECT_NE(message.find("Error: something broke"), std::string::npos) << message;
    EXPECT_NE(message.find("out-15\n"), std::string::npos) << message;
    EXPECT_NE(message.find("out-7\n"), std::string::npos) << message;
    EXPECT_EQ(message.find("out-6\n"), std::string::npos) << "more than 10 lines: " << message;
    EXPECT_EQ(message.find("fd.log") != std::string::npos, !work.empty()) << message;
  }
}

TEST(PlanWithFastDownward, KilledBySignal) {
  test::TempDir dir;
  const std::string exe = writeScript(dir, "fake-crash.sh", "echo crashing\nkill -9 $$\n");
  const InputError e = planError(blockedPair(), optionsFor(exe, dir.file("w")));
  EXPECT_EQ(e.code(), ExitCode::kInternal);
  EXPECT_NE(std::string(e.what()).find("signal 9"), std::string::npos) << e.what();
}

TEST(PlanWithFastDownward, MissingOrNotExecutable) {
  test::TempDir dir;
  const std::string plain = dir.file("not-executable.sh");
  std::ofstream(plain) << "#!/bin/sh\nexit 0\n";
  fs::permissions(plain, fs::perms::owner_read | fs::perms::owner_write);
  const std::string no_shebang = dir.file("no-shebang");
  std::ofstream(no_shebang) << "\x7f"
                            << "ELF garbage\n";
  fs::permissions(no_shebang, fs::perms::owner_all);
  for (const std::string& exe : {dir.file("missing.py"), plain, dir.path().string(), std::string(),
                                 std::string("no-such-fast-downward-on-path"), no_shebang}) {
    const InputError e = planError(blockedPair(), optionsFor(exe, dir.file("w")));
    EXPECT_EQ(e.code(), ExitCode::kFileNotFound) << "'" << exe << "': " << e.what();
  }
}

TEST(PlanWithFastDownward, PlansThatDisagreeAreErrors) {
  test::TempDir dir;
  struct Case {
    std::string plan;
    std::string contains;
  };
  const std::vector<Case> cases = {
      // b blocks a's grasp: not applicable under docs/design.md's semantics.
      {"(grasp a)\n(grasp b)\n; cost = 2 (general cost)\n", "invalid"},
      // Leaves a on the table.
      {"(grasp b)\n; cost = 1 (general cost)\n", "invalid"},
      {"(push a dir1)\n(grasp a)\n(grasp b)\n; cost = 4 (general cost)\n",
       "reports plan cost 4, tableclear computes 5"},
      {"(grasp c)\n", "cannot read"},
  };
  for (const Case& c : cases) {
    const std::string exe = fakeSolver(dir, c.plan);
    const InputError e = planError(blockedPair(), optionsFor(exe, dir.file("w")));
    EXPECT_EQ(e.code(), ExitCode::kInternal) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.contains), std::string::npos) << e.what();
  }
}

TEST(PlanWithFastDownward, StalePlanIsNotRead) {
  test::TempDir dir;
  const std::string work = dir.file("w");
  fs::create_directories(work);
  std::ofstream(fs::path(work) / "sas_plan") << "(grasp b)\n(push a dir1)\n(grasp a)\n";
  const std::string exe = writeScript(dir, "fake-noplan.sh", "exit 0\n");
  const InputError e = planError(blockedPair(), optionsFor(exe, work));
  EXPECT_EQ(e.code(), ExitCode::kInternal);
  EXPECT_NE(std::string(e.what()).find("no sas_plan"), std::string::npos) << e.what();
}

TEST(PlanWithFastDownward, BadOptions) {
  FastDownwardOptions options = optionsFor("/bin/true", "");
  options.timeout = std::chrono::milliseconds(0);
  EXPECT_THROW(planWithFastDownward(blockedPair(), options), tableclear::InvalidArgument);
  options.timeout = std::chrono::seconds(1);
  options.search = "";
  EXPECT_THROW(planWithFastDownward(blockedPair(), options), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::symbolic
