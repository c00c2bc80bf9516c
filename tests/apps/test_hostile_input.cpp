// Hostile input at every boundary of the real tableclear binary (issue 20): each file or value
// that once crashed it, hung it, ate gigabytes or escaped as exit 40 must now give a message
// naming what is wrong, its documented 3x exit code and no output left behind. The CLI runs
// under `timeout` and `prlimit --as` so that a regression fails the test instead of the machine.
// The issue's bounds: each run under 1 GiB resident (asserted: the children's peak RSS) and
// under 5 s (the slowest run's wall time is recorded as the test property `slowest_cli_s` and
// printed, not asserted: the suite asserts nothing on time).

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using tableclear::test::CliRun;
using tableclear::test::runShell;

const std::string kData = TABLECLEAR_DATA_DIR;
const std::string kScene = kData + "/scenes/thesis/simple3_1.json";

#if defined(__SANITIZE_ADDRESS__)
// Under ASan (scripts/sanitize.sh --all) the binary reserves terabytes of address space for its
// shadow memory, so an address-space limit would stop it at start: ASan's own resident-memory
// limit bounds it instead, and the slower instrumented binary gets a wider time bound.
const std::string kBounded =
    "timeout -s KILL 60 env ASAN_OPTIONS=\"$ASAN_OPTIONS:hard_rss_limit_mb=2048\" ";
#else
const std::string kBounded = "timeout -s KILL 20 prlimit --as=2147483648 ";
#endif

class Hostile : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  /// The CLI with `args`, killed after 20 s or when it maps more than 2 GiB (under ASan: 60 s,
  /// 2 GiB resident) — code -1 / 124 / a signal's 128 + n then, none of which a test accepts.
  CliRun cli(const std::string& args) {
    const auto t0 = std::chrono::steady_clock::now();
    CliRun r = runShell(kBounded + std::string(TABLECLEAR_CLI) + " " + args);
    slowest_s_ = std::max(
        slowest_s_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return r;
  }
  void TearDown() override {
    RecordProperty("slowest_cli_s", std::to_string(slowest_s_));
    std::printf("slowest CLI run of this test: %.2f s\n", slowest_s_);
#if !defined(__SANITIZE_ADDRESS__)  // ASan's shadow memory inflates the RSS; its own limit holds
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);  // the largest of every finished descendant, in KiB
    EXPECT_LE(usage.ru_maxrss, 1L << 20) << "a CLI run used more than 1 GiB";
#endif
  }
  double slowest_s_ = 0.0;
  /// No file or folder of the temporary folder is named `prefix`*.
  bool nothingNamed(const std::string& prefix) const {
    for (const auto& e : fs::directory_iterator(dir_.path())) {
      if (e.path().filename().string().rfind(prefix, 0) == 0) return false;
    }
    return true;
  }
  /// A scene like simple3_1 with `objects_json` as its objects array.
  std::string scene(const std::string& name, const std::string& objects_json,
                    const std::string& camera = "") const {
    return write(name, R"({"format": "tableclear-scene/1", "name": "hostile",
      "table": {"center": [0.75, 0.0], "size": [1.2, 1.0]},)" +
                           camera + R"( "objects": )" + objects_json + "}");
  }
  static std::string box(const std::string& name, const std::string& xyz = "[0.6, 0.1, 0.03]",
                         const std::string& size = "[0.06, 0.06, 0.06]") {
    return R"({"name": ")" + name + R"(", "shape": "box", "xyz": )" + xyz + R"(, "size": )" + size +
           "}";
  }
  tableclear::test::TempDir dir_;
};

/// `r` exited with `code` and its output says `words`.
::testing::AssertionResult refused(const CliRun& r, int code, const std::string& words) {
  if (r.code == code && r.output.find(words) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "expected exit " << code << " and \"" << words << "\", got exit " << r.code << ":\n"
         << r.output.substr(0, 2000);
}

// ------------------------------------------------------------------ 1. point clouds

TEST_F(Hostile, PcdWithoutAHeaderIsMalformedNotACrash) {
  write("empty.pcd", "");
  write("four.pcd", "abcd");
  write("noheader.pcd", "0 0 0\n1 1 1\n");
  for (const char* f : {"empty.pcd", "four.pcd", "noheader.pcd"}) {
    EXPECT_TRUE(refused(cli(std::string("perceive ") + path(f) + " --json " + path("out.json")), 32,
                        "no PCD header"));
  }
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, PcdHeadersThatLieAreRefusedBeforePclReadsThem) {
  const std::string head = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  // POINTS disagrees with WIDTH x HEIGHT
  write("count.pcd", head + "WIDTH 3\nHEIGHT 1\nPOINTS 4\nDATA ascii\n0 0 0\n1 1 1\n2 2 2\n");
  EXPECT_TRUE(refused(cli("perceive " + path("count.pcd")), 32, "WIDTH x HEIGHT is not POINTS"));
  // 10^7 points claimed, 2 lines given
  write("short.pcd",
        head + "WIDTH 10000000\nHEIGHT 1\nPOINTS 10000000\nDATA ascii\n0 0 0\n1 1 1\n");
  EXPECT_TRUE(refused(cli("perceive " + path("short.pcd")), 32, "fewer data lines"));
  write("shortbin.pcd",
        head + "WIDTH 1000\nHEIGHT 1\nPOINTS 1000\nDATA binary\n" + std::string(120, '\0'));
  EXPECT_TRUE(refused(cli("perceive " + path("shortbin.pcd")), 32, "data shorter"));
  write("huge.pcd", head + "WIDTH 60000000\nHEIGHT 1\nPOINTS 60000000\nDATA binary\n");
  EXPECT_TRUE(refused(cli("perceive " + path("huge.pcd")), 33, "points per cloud"));
  write("zero.pcd", head + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n");
  EXPECT_TRUE(refused(cli("perceive " + path("zero.pcd")), 33, "the cloud has no points"));
  write("nosize.pcd",
        "VERSION .7\nFIELDS x y z\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
        "DATA ascii\n0 0 0\n");
  EXPECT_TRUE(refused(cli("perceive " + path("nosize.pcd")), 32, "no SIZE line"));
}

TEST_F(Hostile, PlyClaimingABillionVerticesIsRefusedWithoutAllocatingThem) {
  const std::string body(15000 * 12, '\x01');  // 15k real float x, y, z vertices
  write("billion.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n" +
            body);
  EXPECT_TRUE(refused(cli("perceive " + path("billion.ply") + " --json " + path("out.json")), 33,
                      "points per cloud"));
  write("short.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 20000\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n" +
            body);
  EXPECT_TRUE(refused(cli("perceive " + path("short.ply")), 32, "data shorter"));
  write("ascii.ply",
        "ply\nformat ascii 1.0\nelement vertex 3000\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n0 0 0\n");
  EXPECT_TRUE(refused(cli("perceive " + path("ascii.ply")), 32, "data shorter"));
  write("noply.ply", "format ascii 1.0\n");
  EXPECT_TRUE(refused(cli("perceive " + path("noply.ply")), 32, "not a PLY file"));
  write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  EXPECT_TRUE(refused(cli("perceive " + path("noend.ply")), 32, "end_header"));
  write("zero.ply",
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n");
  EXPECT_TRUE(refused(cli("perceive " + path("zero.ply")), 33, "the cloud has no points"));
  EXPECT_TRUE(nothingNamed("out"));
}

// Found by fuzzing (fuzz/RESULTS.md): PCL aborts on uchar colours out of order and allocates
// obj_info's num_cols x num_rows points whatever the vertex count (8.9 GB and growing).
TEST_F(Hostile, PlyLayoutsPclAbortsOnOrOverAllocatesForAreRefused) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string body(20 * 15, '\x01');
  write("bgr.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 20\n" + xyz +
                       "property uchar blue\nproperty uchar green\nproperty uchar red\n"
                       "end_header\n" +
                       body);
  EXPECT_TRUE(refused(cli("perceive " + path("bgr.ply") + " --json " + path("out.json")), 32,
                      "uchar blue without red"));
  write("organised.ply",
        "ply\nformat binary_little_endian 1.0\nobj_info num_cols 15000\nobj_info num_rows 15000\n"
        "element vertex 20\n" +
            xyz + "end_header\n" + body.substr(0, 20 * 12));
  EXPECT_TRUE(refused(cli("perceive " + path("organised.ply") + " --json " + path("out.json")), 32,
                      "is not the vertex count"));
  EXPECT_TRUE(nothingNamed("out"));
}

// ------------------------------------------------------------------ 2. URDF

TEST_F(Hostile, UrdfNested100kDeepIsMalformedNotAStackOverflow) {
  std::string xml = "<robot name='deep'>";
  xml.reserve(1200000);
  for (int i = 0; i < 100000; ++i) xml += "<a>";
  for (int i = 0; i < 100000; ++i) xml += "</a>";
  xml += "</robot>";
  write("deep.urdf", xml);
  EXPECT_TRUE(refused(cli("reach --urdf " + path("deep.urdf") +
                          " --base-link a --tip-link b --json " + path("out.json")),
                      32, "nested more than 64 deep"));
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, UrdfTextUrdfdomOrTinyXmlWouldCrashOnIsRefused) {
  // Found by fuzz/fuzz_urdf.cpp (fuzz/RESULTS.md): a '%' urdfdom uses as a printf format (the
  // Release CLI aborted: "%n in writable segment detected"), and a file that ends inside a
  // UTF-8 sequence, on which TinyXML reads past its buffer.
  const std::string robot = "<robot name='r'>\n  <link name='base'/>\n  <link name='tip'>";
  write("percent.urdf", robot + "<collision><origin xyz='0 %n 0'/></collision></link>\n</robot>\n");
  write("cut.urdf", robot + "</link>\n</robot>\n<!-- \xCE");
  for (const auto& [file, words] : {std::pair<std::string, std::string>{"percent.urdf", "is '%'"},
                                    {"cut.urdf", "well-formed UTF-8"}}) {
    EXPECT_TRUE(refused(cli("reach --urdf " + path(file) + " --base-link base --tip-link tip " +
                            "--json " + path("out.json")),
                        32, words));
    EXPECT_TRUE(nothingNamed("out"));
  }
}

// ------------------------------------------------------------------ 3. calibration YAML

TEST_F(Hostile, CalibrationYamlNested100kDeepIsMalformed) {
  std::string flow =
      "%YAML:1.0\n---\nK1: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  write("flow.yaml", flow);
  std::string block = "%YAML:1.0\n---\n";
  for (int i = 0; i < 100000; ++i) block += std::string(static_cast<size_t>(i % 100), ' ') + "a:\n";
  write("block.yaml", block);
  std::string dashes = "%YAML:1.0\n---\nK1: ";
  for (int i = 0; i < 100000; ++i) dashes += "- ";
  write("dashes.yaml", dashes + "1\n");
  for (const char* f : {"flow.yaml", "block.yaml", "dashes.yaml"}) {
    EXPECT_TRUE(refused(cli(std::string("stereo match l.png r.png --calib ") + path(f) + " --out " +
                            path("out.pcd")),
                        32, "levels deep"));
  }
  EXPECT_TRUE(nothingNamed("out"));
}

// Found by fuzzing: 37 and 45 bytes on which OpenCV 4.6's YAML parser loops for minutes; only the
// layout OpenCV writes reaches it now.
TEST_F(Hostile, CalibrationYamlOpenCvLoopsOnIsRefusedByItsLayout) {
  write("indented.yaml", "%YAML:1.0\n   cols: 1\n - - - -0: 640\nimage_he_");
  write("document.yaml", "%YAML:1.0\n---%YAML:1\nK1: - .0\n---\n");
  for (const char* f : {"indented.yaml", "document.yaml"}) {
    EXPECT_TRUE(refused(cli(std::string("stereo match l.png r.png --calib ") + path(f) + " --out " +
                            path("out.pcd")),
                        32, "laid out as OpenCV writes it"));
  }
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, CalibrationWithHugeViewsOrAWrongFormatIsInvalidContent) {
  // A complete calibration, then one bad key.
  const std::string mat3 =
      "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., "
      "320., 0., 500., 240., 0., 0., 1. ]\n";
  const std::string good =
      "%YAML:1.0\n---\nimage_width_1: 640\nimage_height_1: 480\n"
      "image_width_2: 640\nimage_height_2: 480\nK1: " +
      mat3 + "K2: " + mat3 +
      "D1: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n"
      "D2: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n"
      "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n"
      "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n"
      "   data: [ -0.1, 0., 0. ]\n";
  write("views.yaml", good + "views: 1e300\n");
  EXPECT_TRUE(refused(
      cli("stereo match l.png r.png --calib " + path("views.yaml") + " --out " + path("out.pcd")),
      33, "'views'"));
  write("format.yaml", good + "format: \"something-else/2\"\n");
  EXPECT_TRUE(refused(
      cli("stereo match l.png r.png --calib " + path("format.yaml") + " --out " + path("out.pcd")),
      33, "'format'"));
  EXPECT_TRUE(nothingNamed("out"));
}

// ------------------------------------------------------------------ 4. 1e400 in every JSON reader

TEST_F(Hostile, AnOverflowingNumberIsMalformedInEveryJsonReader) {
  const std::string big = "1e400";
  write("objects.json", R"({"format": "tableclear-objects/1", "table": )" + big + "}");
  write("state.json", R"({"format": "tableclear-state/1", "x": )" + big + "}");
  write("plan.json", R"({"format": "tableclear-plan/1", "x": )" + big + "}");
  write("pose.json", R"({"xyz": [)" + big + R"(, 0, 0], "quaternion_xyzw": [0, 0, 0, 1]})");
  write("config.json", R"({"downsample_leaf_m": )" + big + "}");
  write("cloud.pcd",
        "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
        "HEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0\n");
  const std::string out = " --json " + path("out.json");
  EXPECT_TRUE(
      refused(cli("state --objects " + path("objects.json") + out), 32, "range of a double"));
  EXPECT_TRUE(refused(cli("plan --state " + path("state.json") + out), 32, "range of a double"));
  EXPECT_TRUE(refused(cli("render " + path("objects.json") + " --out " + path("out.svg")), 32,
                      "range of a double"));
  EXPECT_TRUE(refused(cli("render " + path("state.json") + " --out " + path("out.svg")), 32,
                      "range of a double"));
  EXPECT_TRUE(refused(
      cli("render " + kScene + " --plan " + path("plan.json") + " --out " + path("out.svg")), 32,
      "range of a double"));
  EXPECT_TRUE(
      refused(cli("perceive " + path("cloud.pcd") + " --config " + path("config.json") + out), 32,
              "range of a double"));
  EXPECT_TRUE(refused(cli("perceive " + path("cloud.pcd") + " --set downsample_leaf_m=1e400" + out),
                      30, "finite numbers"));
  EXPECT_TRUE(refused(
      cli("perceive " + path("cloud.pcd") + " --camera-pose-file " + path("pose.json") + out), 32,
      "range of a double"));
  EXPECT_TRUE(nothingNamed("out"));
}

// ------------------------------------------------------------------ 5. caps on scene content

TEST_F(Hostile, AMillionObjectSceneIsRefusedAtReadTime) {
  std::string objects = "[";
  objects.reserve(30000000);
  for (int i = 0; i < 1000000; ++i) {
    objects += (i ? ",{\"name\":\"o" : "{\"name\":\"o") + std::to_string(i) +
               "\",\"shape\":\"box\",\"xyz\":[0.6,0,0.03],\"size\":[0.06,0.06,0.06]}";
  }
  scene("million.json", objects + "]");
  EXPECT_TRUE(refused(cli("state " + path("million.json") + " --json " + path("out.json")), 33,
                      "at most 64 objects"));
  EXPECT_TRUE(refused(cli("render " + path("million.json") + " --out " + path("out.svg")), 33,
                      "at most 64 objects"));
  std::string seventy = "[";
  for (int i = 0; i < 70; ++i) seventy += (i ? "," : "") + box("o" + std::to_string(i));
  scene("seventy.json", seventy + "]");
  EXPECT_TRUE(refused(cli("plan --scene " + path("seventy.json") + " --json " + path("out.json")),
                      33, "at most 64 objects"));
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, HugeOrEscapeCarryingNamesAreRefusedAndNotEchoedRaw) {
  scene("long.json", "[" + box(std::string(10 * 1024 * 1024, 'n')) + "]");
  EXPECT_TRUE(refused(cli("render " + path("long.json") + " --out " + path("out.svg")), 33,
                      "at most 256 bytes"));
  // ESC [ 2 J (clear screen) inside a name: refused, and the message shows it escaped.
  scene("escape.json", "[" + box("evil\\u001b[2J") + "]");
  const CliRun r = cli("state " + path("escape.json") + " --json " + path("out.json"));
  EXPECT_EQ(r.code, 33) << r.output;
  EXPECT_NE(r.output.find("control characters"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << r.output;
  // the same for the perception and state documents
  write("objects.json", R"({"format": "tableclear-objects/1", "table": {"normal": [0, 0, 1],
    "d": 0, "hull": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}, "objects": [{"name": "a\u001b[2J",
    "top_points": []}]})");
  const CliRun o = cli("state --objects " + path("objects.json") + " --json " + path("out.json"));
  EXPECT_EQ(o.code, 33) << o.output;
  EXPECT_NE(o.output.find("control characters"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find('\x1b'), std::string::npos) << o.output;
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, CoordinatesAndSizesFarBeyondATableAreRefusedBeforeSimulation) {
  scene("far.json", "[" + box("a", "[1e308, 0, 0.03]") + "]");
  EXPECT_TRUE(refused(cli("run " + path("far.json") +
                          " --physics mujoco --max-iterations 1 --out " + path("out_far")),
                      33, "in [-100, 100]"));
  scene("big.json", "[" + box("a", "[0.6, 0, 0.03]", "[1e300, 0.06, 0.06]") + "]");
  EXPECT_TRUE(refused(cli("run " + path("big.json") +
                          " --physics mujoco --max-iterations 1 --out " + path("out_big")),
                      33, "in (0, 10]"));
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, AHugeCameraIsInvalidContentAndLeavesNoFolder) {
  scene("camera.json", "[" + box("a") + "]", R"( "camera": {"width": 200000, "height": 200000},)");
  EXPECT_TRUE(
      refused(cli("run " + path("camera.json") + " --max-iterations 1 --out " + path("out_run")),
              33, "camera.width"));
  EXPECT_TRUE(nothingNamed("out"));
}

TEST_F(Hostile, CameraIntrinsicsFromAFileAreContentErrors) {
  // calibrate simulate writes views and their poses; a bad intrinsics file is then 33, not 30.
  // (Rendering maps more than cli()'s 2 GiB: this setup step runs without the limit.)
  const CliRun made = runShell("timeout -s KILL 60 " + std::string(TABLECLEAR_CLI) +
                               " calibrate simulate -q --views 4 --out " + path("he"));
  ASSERT_EQ(made.code, 0) << made.output;
  write("intr.json", R"({"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 1e300,
                         "height": 480})");
  EXPECT_TRUE(refused(
      cli("calibrate hand-eye --images " + path("he") + " --poses " + path("he/poses.json") +
          " --intrinsics " + path("intr.json") + " --out " + path("out_he")),
      33, "width"));
  write("intr2.json", R"({"fx": -5, "fy": 500, "cx": 320, "cy": 240, "width": 640,
                          "height": 480})");
  EXPECT_TRUE(refused(
      cli("calibrate hand-eye --images " + path("he") + " --poses " + path("he/poses.json") +
          " --intrinsics " + path("intr2.json") + " --out " + path("out_he")),
      33, "fx"));
  EXPECT_TRUE(nothingNamed("out"));
}

// ------------------------------------------------------------------ 7. special output files

TEST_F(Hostile, DevFullAsOutputIsAnOutputErrorAndTheDeviceStays) {
  if (::geteuid() != 0) GTEST_SKIP() << "not root: /dev/full could not be replaced anyway";
  struct stat before {};
  if (::stat("/dev/full", &before) != 0 || !S_ISCHR(before.st_mode)) {
    GTEST_SKIP() << "no /dev/full character device here";
  }
  EXPECT_TRUE(refused(cli("state " + kScene + " --json /dev/full"), 34, "/dev/full"));
  struct stat after {};
  ASSERT_EQ(::stat("/dev/full", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode)) << "/dev/full was replaced by a regular file";
  EXPECT_EQ(cli("state " + kScene + " --json /dev/null").code, 0);
  ASSERT_EQ(::stat("/dev/null", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode)) << "/dev/null was replaced by a regular file";
}

TEST_F(Hostile, AFifoAsOutputIsWrittenThroughNotReplaced) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  const CliRun r = runShell("cat " + path("fifo") + " > " + path("got.json") + " & " +
                            "timeout -s KILL 20 " + std::string(TABLECLEAR_CLI) + " state -q " +
                            kScene + " --json " + path("fifo") + "; code=$?; wait; exit $code");
  EXPECT_EQ(r.code, 0) << r.output;
  struct stat st {};
  ASSERT_EQ(::stat(path("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced by a regular file";
  std::ifstream in(path("got.json"));
  const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(got.find("tableclear-state/1"), std::string::npos) << got.substr(0, 200);
}

// ------------------------------------------------------------------ 8. no empty folders

TEST_F(Hostile, FailedRunsLeaveNoEmptyOutputFolder) {
  write("bad.json", "{not json");
  scene("far.json", "[" + box("a", "[1e308, 0, 0.03]") + "]");
  EXPECT_EQ(cli("run " + path("bad.json") + " --out " + path("out_a/deeper")).code, 32);
  EXPECT_EQ(cli("run " + path("far.json") + " --out " + path("out_b")).code, 33);
  // a failure after the folder was made (--sensor stereo is checked after it): still removed
  EXPECT_EQ(
      cli("run " + kScene + " --sensor stereo --physics kinematic --out " + path("out_c")).code,
      30);
  EXPECT_TRUE(nothingNamed("out"));
  // a folder that existed before stays, even when empty
  fs::create_directories(path("mine"));
  EXPECT_EQ(cli("run " + path("bad.json") + " --out " + path("mine")).code, 32);
  EXPECT_TRUE(fs::is_directory(path("mine")));
}

}  // namespace
