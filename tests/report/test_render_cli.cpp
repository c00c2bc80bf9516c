// The real binary: `tableclear render` on scene, objects and state files, its bad-input exit
// codes, and `tableclear run --report` on the embedded scene, checked in a real browser
// (headless Chromium) when /usr/bin/chromium exists.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/pipeline/trace.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using tableclear::test::CliRun;
using tableclear::test::runCli;
using tableclear::test::runShell;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos;
       p = text.find(what, p + what.size()))
    ++n;
  return n;
}

const std::string kData = TABLECLEAR_DATA_DIR;

class RenderCli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  tableclear::test::TempDir dir_;
};

TEST_F(RenderCli, StateDocumentDrawsEveryObjectAndFact) {
  const std::string scene = kData + "/scenes/thesis/simple4_1.json";
  ASSERT_EQ(runCli("state " + scene + " --json " + path("s.json") + " -q").code, 0);
  ASSERT_EQ(runCli("plan --state " + path("s.json") + " --json " + path("p.json")).code, 0);
  const CliRun r =
      runCli("render " + path("s.json") + " --plan " + path("p.json") + " --out " + path("s.svg"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("s.json")));
  const auto plan = nlohmann::json::parse(tableclear::readTextFile(path("p.json")));
  const std::string svg = tableclear::readTextFile(path("s.svg"));
  EXPECT_EQ(count(svg, "class=\"object\""), doc["objects"].size());
  for (const auto& o : doc["objects"]) {
    EXPECT_EQ(count(svg, "id=\"object-" + o["name"].get<std::string>() + "\""), 1u);
  }
  EXPECT_EQ(count(svg, "class=\"relation on\""), doc["facts"]["on"].size());
  EXPECT_EQ(count(svg, "class=\"relation block_grasp\""), doc["facts"]["block_grasp"].size());
  EXPECT_EQ(count(svg, "class=\"relation block_push\""), doc["facts"]["block_push"].size());
  EXPECT_EQ(count(svg, "class=\"push"), doc["pushes"].size());
  ASSERT_FALSE(plan["plan"].empty());
  EXPECT_EQ(count(svg, "id=\"first-action\""), 1u);
  EXPECT_NE(svg.find(plan["plan"][0].get<std::string>()), std::string::npos);
}

TEST_F(RenderCli, SceneAndObjectsToPng) {
  const CliRun a =
      runCli("render " + kData + "/scenes/thesis/comparison1.json --out " + path("scene.png"));
  ASSERT_EQ(a.code, 0) << a.output;
  const std::string png = tableclear::readTextFile(path("scene.png"));
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // The embedded default scene via a written scene file, to SVG with a capitalised extension.
  const CliRun b = runCli("render " + std::string(TABLECLEAR_SOURCE_DIR) +
                          "/data/scenes/default.json --out " + path("d.SVG") + " -q");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(count(tableclear::readTextFile(path("d.SVG")), "class=\"object\""), 7u);
}

TEST_F(RenderCli, BadInputGivesItsExitCodeAndNoFile) {
  const std::string good = std::string(TABLECLEAR_SOURCE_DIR) + "/data/scenes/default.json";
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  const Case cases[] = {
      {"render " + good + " --out " + path("x.gif"), 30, ".svg or .png"},
      {"render " + path("missing.json") + " --out " + path("x.svg"), 31, "missing.json"},
      {"render " + write("bad.json", "{oops") + " --out " + path("x.svg"), 32, "bad.json"},
      {"render " + write("other.json", R"J({"format":"tableclear-run/1"})J") + " --out " +
           path("x.svg"),
       33, "tableclear-run/1"},
      {"render " + good + " --plan " +
           write("p.json", R"J({"format":"tableclear-plan/1","plan":["(grasp zz)"]})J") +
           " --out " + path("x.svg"),
       33, "zz"},
      {"render " + good + " --out " + path("no/such/dir/x.svg"), 34, "x.svg"},
      {"render --out " + path("x.svg"), 30, "input"},
  };
  for (const auto& c : cases) {
    const CliRun r = runCli(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(path("x.svg")) || fs::exists(path("x.gif"))) << c.args;
  }
}

// The main job with --report, then the page in a real browser.
TEST_F(RenderCli, RunReportOfTheDefaultSceneWorksInABrowser) {
  const CliRun run = runCli("run --report --out " + path("run") + " -q");
  ASSERT_EQ(run.code, 0) << run.output;
  const std::string report_path = path("run/report.html");
  ASSERT_TRUE(fs::exists(report_path));
  const auto size = fs::file_size(report_path);
  EXPECT_LT(size, 3u * 1024u * 1024u) << "report.html is " << size << " bytes";
  const std::string html = tableclear::readTextFile(report_path);
  const auto summary = nlohmann::json::parse(tableclear::readTextFile(path("run/summary.json")));
  const int iterations = summary["iterations"].get<int>();
  EXPECT_EQ(count(html, "class=\"iteration\""), static_cast<std::size_t>(iterations));
  // A camera image per iteration, the initial one twice (summary and first iteration), and one
  // of the arm during each action.
  const int actions = summary["actions"].get<int>();
  EXPECT_EQ(count(html, "class=\"camera\""), static_cast<std::size_t>(iterations + 2 + actions));
  EXPECT_EQ(count(html, "id=\"action-"), static_cast<std::size_t>(actions));
  EXPECT_NE(html.find("<td data-key=\"actions\">" + std::to_string(summary["actions"].get<int>()) +
                      "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"pushes\">" + std::to_string(summary["pushes"].get<int>()) +
                      "</td>"),
            std::string::npos);
  // The trace is the same with and without the report (rendering colour changes nothing).
  const CliRun plain = runCli("run --out " + path("plain") + " -q");
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_EQ(fs::exists(path("plain/report.html")), false);
  EXPECT_EQ(
      tableclear::pipeline::timingFreeJson(tableclear::readTextFile(path("plain/trace.jsonl"))),
      tableclear::pipeline::timingFreeJson(tableclear::readTextFile(path("run/trace.jsonl"))));

  const std::string chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "no " << chromium << ": the browser check is skipped";
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --user-data-dir=" + path("profile") +
      " --enable-logging=stderr --v=0 ";
  const std::string url = "file://" + report_path;
  // The DOM after load: the page's own check counts the images that decoded.
  const CliRun dom = runShell("timeout 120 " + chromium + flags + "--dump-dom " + url);
  ASSERT_EQ(dom.code, 0) << dom.output.substr(0, 4000);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom.output, m, std::regex("data-images-ok=\"([0-9]+)\"")))
      << "the page's script did not run";
  EXPECT_EQ(std::stoi(m[1]), 2 * iterations + 2 + actions)
      << "every camera, action and segmentation image decoded";
  EXPECT_NE(dom.output.find("data-images-bad=\"0\""), std::string::npos);
  // Chromium logs every console message of the page as "…:CONSOLE(…)" (all at level INFO); the
  // page writes none unless something is wrong.
  std::smatch console;
  EXPECT_FALSE(std::regex_search(dom.output, console, std::regex(":CONSOLE[^\n]*")))
      << console.str();
  // A screenshot of the page.
  const std::string shot = path("report.png");
  const CliRun s =
      runShell("timeout 120 " + chromium + flags +
               "--hide-scrollbars --window-size=1200,3000 --screenshot=" + shot + " " + url);
  ASSERT_EQ(s.code, 0) << s.output.substr(0, 4000);
  ASSERT_TRUE(fs::exists(shot));
  const std::string png = tableclear::readTextFile(shot);
  EXPECT_GT(png.size(), 10000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Kept for people: build-report/tests/report_screenshot.png.
  std::error_code ec;
  fs::copy_file(shot, "report_screenshot.png", fs::copy_options::overwrite_existing, ec);
}

}  // namespace
