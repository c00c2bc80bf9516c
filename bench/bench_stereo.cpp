// Time per frame of the stereo depth source (thesis § 4.2: SGBM ≈ 0.25 s and BM ≈ 0.17 s on
// 4× downscaled 5 Mpx images): matching a rendered 640×480 pair of a thesis scene with BM and
// SGBM at downscale 1, 2 and 4, and rendering the pair. Exact calibration (the renderer's), so
// the figures are the matcher's alone.
#include <benchmark/benchmark.h>

#include <string>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/pipeline/stereo_sim_environment.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/stereo/stereo.hpp"

namespace {

using namespace tableclear;

const std::string kScene = std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/comparison1.json";

struct Fixture {
  Scene scene = readScene(kScene);
  pipeline::StereoRigOptions rig;
  pipeline::StereoPair pair;
  Fixture() {
    sim::SimOptions options;
    options.textured = true;
    sim::World world(scene, options);
    pair = pipeline::renderPair(world, scene, rig);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_Match(benchmark::State& state, stereo::Algorithm algorithm) {
  const Fixture& f = fixture();
  stereo::MatchOptions options;
  options.algorithm = algorithm;
  options.block_size = algorithm == stereo::Algorithm::kBm ? 9 : 5;
  options.downscale = static_cast<int>(state.range(0));
  const stereo::StereoMatcher matcher(pipeline::exactRigCalibration(f.scene, f.rig), options);
  stereo::MatchTimes times;
  double match_ms = 0.0;
  for (auto _ : state) {
    DepthFrame frame = matcher.match(f.pair.image1, f.pair.image2, &times);
    benchmark::DoNotOptimize(frame.depth_m.data());
    match_ms += times.match_ms;
  }
  state.counters["match_ms"] = match_ms / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_Match, sgbm, stereo::Algorithm::kSgbm)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Match, bm, stereo::Algorithm::kBm)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);

void BM_RenderPair(benchmark::State& state) {
  const Fixture& f = fixture();
  sim::SimOptions options;
  options.textured = true;
  sim::World world(f.scene, options);
  pipeline::renderPair(world, f.scene,
                       f.rig);  // the GL context and textures are made on the first render
  for (auto _ : state) {
    pipeline::StereoPair pair = pipeline::renderPair(world, f.scene, f.rig);
    benchmark::DoNotOptimize(pair.image1.data.data());
  }
}
BENCHMARK(BM_RenderPair)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
