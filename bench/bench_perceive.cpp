// Perception per 640×480 frame: per stage (reported as counters, ms) and in total, on the
// virtual camera's view of a thesis scene, of the default scene (the issue 17 target: ≤ 150 ms
// from the oblique camera, the thesis's Kinect pose) and on the real mug capture.

#include <string>

#include <benchmark/benchmark.h>

#include "tableclear/core/benchmark_scenes.hpp"
#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/perceive.hpp"

namespace {

using namespace tableclear;

#ifndef TABLECLEAR_DATA_DIR
#define TABLECLEAR_DATA_DIR TABLECLEAR_SOURCE_DIR "/data"
#endif

void run(benchmark::State& state, const perception::PerceptionInput& input) {
  perception::PerceptionTimings sum;
  std::size_t objects = 0;
  for (auto _ : state) {
    const auto r = perception::perceive(input);
    benchmark::DoNotOptimize(r.objects.data());
    sum.filter_ms += r.timings.filter_ms, sum.table_ms += r.timings.table_ms;
    sum.segment_ms += r.timings.segment_ms, sum.model_ms += r.timings.model_ms,
        sum.total_ms += r.timings.total_ms;
    objects = r.objects.size();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["filter_ms"] = sum.filter_ms / n;
  state.counters["table_ms"] = sum.table_ms / n;
  state.counters["segment_ms"] = sum.segment_ms / n;
  state.counters["model_ms"] = sum.model_ms / n;
  state.counters["total_ms"] = sum.total_ms / n;
  state.counters["objects"] = static_cast<double>(objects);
}

void BM_PerceiveVirtualCamera(benchmark::State& state) {
  const Scene scene = readScene(std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/simple5_1.json");
  const DepthFrame frame = renderDepth(scene);
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  run(state, input);
}
BENCHMARK(BM_PerceiveVirtualCamera)->Unit(benchmark::kMillisecond);

/// The default scene (the main job's) seen by the ray caster with colour and Kinect-like noise
/// (seed 1, as the kinematic environment's first observation) from a benchmark camera.
void perceiveDefaultScene(benchmark::State& state, const std::string& camera_name) {
  const Scene scene = defaultScene();
  const Camera& camera = perceptionBenchmarkCamera(camera_name).camera;
  DepthNoiseOptions noise;
  noise.seed = 1;
  const DepthFrame frame =
      renderDepth(scene, camera,
                  CameraIntrinsics::fromFovy(camera.width, camera.height, camera.fovy_deg), noise);
  const perception::Cloud cloud = perception::cloudFromDepthFrame(frame);
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kCameraPose;
  input.camera_to_scene = frame.camera_to_scene;
  run(state, input);
}

void BM_PerceiveDefaultSceneOblique(benchmark::State& state) {
  perceiveDefaultScene(state, "oblique");
}
BENCHMARK(BM_PerceiveDefaultSceneOblique)->Unit(benchmark::kMillisecond);

void BM_PerceiveDefaultSceneOverhead(benchmark::State& state) {
  perceiveDefaultScene(state, "overhead");
}
BENCHMARK(BM_PerceiveDefaultSceneOverhead)->Unit(benchmark::kMillisecond);

void BM_PerceiveRealMug(benchmark::State& state) {
  const perception::Cloud cloud = perception::readCloud(
      std::string(TABLECLEAR_DATA_DIR) + "/captures/table_scene_mug_stereo_textured.pcd");
  perception::PerceptionInput input;
  input.cloud = &cloud;
  input.frame = perception::FrameSource::kTable;
  run(state, input);
}
BENCHMARK(BM_PerceiveRealMug)->Unit(benchmark::kMillisecond);

void BM_RenderDepth(benchmark::State& state) {
  const Scene scene = readScene(std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/simple5_1.json");
  for (auto _ : state) benchmark::DoNotOptimize(renderDepth(scene).depth_m.data());
}
BENCHMARK(BM_RenderDepth)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
