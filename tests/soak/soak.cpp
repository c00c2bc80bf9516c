// The soak (issue 20): many consecutive runs of the closed loop in one process — kinematic
// physics, random faults, random cluttered scenes of 3–10 objects, all seeded — with the
// process's resident memory read from /proc/self/statm every K runs. A leak, or state that
// grows from run to run, shows as a rising RSS; a crash or a run that does not end by a stop
// rule ends the soak with an error.
//
//   tableclear_soak --runs 500 --every 50 --seed 1 [--width 480] [--csv rss.csv]
//
// Prints one line per sample (run, RSS MB, seconds so far, runs cleared so far) and a verdict:
// flat when the RSS after the last run is within --tolerance (default 10 %, at least 4 MB) of
// the RSS after the first sample. Exit status 0 flat and no error, 1 otherwise, 2 bad usage.
//
// Run i: a scene of 3 + (i mod 8) objects (core/random_scene.hpp, seeded by seed and i), the
// floating gripper's reach, faults with each probability uniform in [0, 0.3], the camera off
// by up to 1 cm / 1°, depth noise ×1–3 (seeded by seed and i); the camera renders --width
// (default 480) × 3/4 of it pixels, 56 % of VGA, so that 500 runs take minutes.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/faults.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"

namespace {

using namespace tableclear;

/// Resident set size, MB (/proc/self/statm's second field, in pages).
double residentMb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

struct Args {
  int runs = 500;
  int every = 50;
  std::uint32_t seed = 1;
  double tolerance = 0.10;
  int width = 480;  ///< camera image width, px (height 3/4 of it)
  std::string csv;
};

bool parse(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    if (k == "--runs") {
      a->runs = std::atoi(v.c_str());
    } else if (k == "--every") {
      a->every = std::atoi(v.c_str());
    } else if (k == "--seed") {
      a->seed = static_cast<std::uint32_t>(std::strtoul(v.c_str(), nullptr, 10));
    } else if (k == "--tolerance") {
      a->tolerance = std::atof(v.c_str());
    } else if (k == "--width") {
      a->width = std::atoi(v.c_str());
    } else if (k == "--csv") {
      a->csv = v;
    } else {
      return false;
    }
  }
  return a->runs >= 1 && a->every >= 1 && a->tolerance >= 0 && a->width >= 64;
}

pipeline::FaultOptions randomFaults(std::mt19937& gen) {
  std::uniform_real_distribution<double> p(0.0, 0.3), unit(0.0, 1.0), scale(1.0, 3.0);
  pipeline::FaultOptions f;
  f.seed = static_cast<std::uint32_t>(gen());
  f.camera_offset_m = 0.01 * unit(gen);
  f.camera_offset_deg = unit(gen);
  f.depth_noise_scale = scale(gen);
  f.drop_probability = p(gen);
  f.slip_probability = p(gen);
  f.stall_probability = p(gen);
  f.ik_timeout_probability = p(gen);
  return f;
}

/// One run; returns how it stopped.
pipeline::RunResult soakRun(const Args& a, int i) {
  const int objects = 3 + i % 8;
  const std::uint32_t run_seed = a.seed * 100003u + static_cast<std::uint32_t>(i);
  pipeline::ExperimentScene es = pipeline::generatedScenes({objects}, 1, run_seed % 4000u).front();
  // Fewer pixels (the camera's field of view kept): the soak is about memory, and
  // perception on a VGA frame would make 500 runs take an hour on two cores.
  es.scene.camera.width = a.width;
  es.scene.camera.height = a.width * 3 / 4;
  std::mt19937 gen(run_seed);
  const pipeline::FaultOptions faults = randomFaults(gen);
  DepthNoiseOptions noise;
  noise.seed = run_seed;
  pipeline::KinematicEnvironment env(es.scene, noise, geometry::StateOptions{}.pushing_offset_m,
                                     faults);
  pipeline::RunSettings settings;
  settings.arm = pipeline::ArmKind::kFloating;
  settings.prediction = false;
  settings.seed = run_seed;
  pipeline::StandardLoopOptions options = pipeline::loopOptionsFor(settings, es.scene);
  pipeline::applyLoopFaults(options, faults);
  const kinematics::RobotModel robot = pipeline::sceneRobot(es.scene);
  pipeline::RunResult run = pipeline::runLoop(env, robot, options);
  run.records.clear();  // not kept: only the stop matters here
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, &a)) {
    std::fprintf(stderr,
                 "usage: tableclear_soak [--runs N] [--every K] [--seed S] [--tolerance F] "
                 "[--width PX] [--csv FILE]\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<int, double>> samples;
  std::string csv = "run,rss_mb,elapsed_s,cleared\n";
  int cleared = 0;
  std::map<std::string, int> stops;
  std::map<std::string, int> faults;
  for (int i = 0; i < a.runs; ++i) {
    try {
      const pipeline::RunResult run = soakRun(a, i);
      cleared += run.cleared ? 1 : 0;
      ++stops[pipeline::stopReasonName(run.stop)];
      for (const auto& [name, k] : run.faults) faults[name] += k;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "soak: run %d threw: %s\n", i + 1, e.what());
      return 1;
    }
    if ((i + 1) % a.every == 0 || i + 1 == a.runs) {
      const double rss = residentMb();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      samples.emplace_back(i + 1, rss);
      std::printf("run %4d  rss %7.1f MB  %7.1f s  cleared %d\n", i + 1, rss, s, cleared);
      std::fflush(stdout);
      csv += std::to_string(i + 1) + "," + std::to_string(rss) + "," + std::to_string(s) + "," +
             std::to_string(cleared) + "\n";
    }
  }
  if (!a.csv.empty()) std::ofstream(a.csv) << csv;
  const double first = samples.front().second, last = samples.back().second;
  const double allowed = std::max(first * a.tolerance, 4.0);
  std::printf("stops:");
  for (const auto& [name, k] : stops) std::printf(" %s %d", name.c_str(), k);
  std::printf("\nfaults fired:");
  for (const auto& [name, k] : faults) std::printf(" %s %d", name.c_str(), k);
  std::printf("\n");
  const bool flat = last - first <= allowed;
  std::printf(
      "soak: %d runs, %d cleared; RSS %.1f MB after run %d, %.1f MB after run %d: %s "
      "(allowed +%.1f MB)\n",
      a.runs, cleared, first, samples.front().first, last, samples.back().first,
      flat ? "flat" : "GROWING", allowed);
  return flat ? 0 : 1;
}
