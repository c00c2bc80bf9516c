// End-to-end: the real tableclear binary's `perceive` on real files, and `state --objects` on what
// it wrote; bad input fails with a 3x exit code and leaves no output behind.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "tableclear/core/io.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using tableclear::test::CliRun;
using tableclear::test::runCli;

const std::string kMug =
    std::string(TABLECLEAR_DATA_DIR) + "/captures/table_scene_mug_stereo_textured.pcd";

class PerceiveCli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  std::string outputs() const {
    return " --json " + path("o.json") + " --labels " + path("o.pcd") + " --png " + path("o.png");
  }
  void expectNoOutputs() const {
    for (const char* f : {"o.json", "o.pcd", "o.png"}) EXPECT_FALSE(fs::exists(path(f))) << f;
  }
  tableclear::test::TempDir dir_;
};

TEST_F(PerceiveCli, MugSceneWritesObjectsLabelsAndPictureAndStateReadsThem) {
  const CliRun r = runCli("perceive " + kMug + " --camera-frame" + outputs());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("time (ms)"), std::string::npos) << r.output;
  const auto doc = nlohmann::json::parse(tableclear::readTextFile(path("o.json")));
  EXPECT_EQ(doc["format"], "tableclear-objects/1");
  ASSERT_EQ(doc["objects"].size(), 1u);  // the mug
  EXPECT_EQ(doc["objects"][0]["name"], "o0");
  EXPECT_EQ(doc["objects"][0]["centroid"].size(), 3u);
  EXPECT_EQ(doc["objects"][0]["size"].size(), 3u);
  EXPECT_GT(doc["objects"][0]["points"].get<int>(), 100);
  EXPECT_EQ(doc["table"]["normal"].size(), 3u);
  EXPECT_TRUE(doc["table"]["d"].is_number());
  EXPECT_GE(doc["table"]["hull"].size(), 3u);
  for (const char* k : {"filter", "table", "segment", "model"})
    EXPECT_TRUE(doc["timings_ms"][k].is_number()) << k;
  EXPECT_GT(fs::file_size(path("o.pcd")), 1000u);
  EXPECT_GT(fs::file_size(path("o.png")), 100u);
  const std::string png = tableclear::readTextFile(path("o.png"));
  EXPECT_EQ(png.substr(1, 3), "PNG");

  const CliRun s = runCli("state --objects " + path("o.json") + " --json " + path("s.json"));
  ASSERT_EQ(s.code, 0) << s.output;
  const auto state = nlohmann::json::parse(tableclear::readTextFile(path("s.json")));
  ASSERT_EQ(state["objects"].size(), doc["objects"].size());
  EXPECT_EQ(state["objects"][0]["name"], "o0");
}

TEST_F(PerceiveCli, BadInputFailsWithA3xCodeAndLeavesNothing) {
  struct Case {
    std::string what, args;
    int code;
  };
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  std::string nan_cloud =
      header + "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA ascii\n";
  for (int i = 0; i < 100; ++i) nan_cloud += "nan nan nan\n";
  std::string line_cloud =
      header + "WIDTH 2000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2000\nDATA ascii\n";
  for (int i = 0; i < 2000; ++i)
    line_cloud += std::to_string(0.5 + 0.0005 * i) + " 0 " + std::to_string(0.3 * (i % 7)) + "\n";
  const Case cases[] = {
      {"missing file", "perceive " + path("nope.pcd"), 31},
      {"corrupt header",
       "perceive " +
           write("bad.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\nWIDTH x\n"),
       32},
      {"empty cloud",
       "perceive " +
           write("empty.pcd",
                 header + "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n"),
       33},
      {"all NaN", "perceive " + write("nan.pcd", nan_cloud), 33},
      {"no plane", "perceive " + write("lines.pcd", line_cloud), 33},
      {"binary garbage",
       "perceive " + write("garbage.ply", std::string("\x01\x02garbage\x00\xff", 12)), 32},
      {"unknown format", "perceive " + write("cloud.xyz", "0 0 0\n"), 30},
      {"PNG without intrinsics", "perceive " + write("d.png", "x"), 30},
      {"bad option", "perceive " + kMug + " --set plane_threshold_m=-1", 30},
      {"unknown option key", "perceive " + kMug + " --set no_such_key=1", 30},
  };
  for (const auto& c : cases) {
    const CliRun r = runCli(c.args + outputs());
    EXPECT_EQ(r.code, c.code) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << c.what << ": " << r.output;
    expectNoOutputs();
  }
  // An unwritable output: nothing else is left either.
  const CliRun r = runCli("perceive " + kMug + " --camera-frame --json " + path("o.json") +
                          " --png " + path("no/such/dir/o.png"));
  EXPECT_EQ(r.code, 34) << r.output;
  EXPECT_FALSE(fs::exists(path("o.json")));
}

}  // namespace
