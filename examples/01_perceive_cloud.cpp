// Example 1: perceive a point cloud — find the table and the objects on it.
//
//   ./build/examples/01_perceive_cloud [CLOUD.pcd|.ply]
//
// Without an argument it reads the PCL sample capture of a mug on a table
// (data/captures/table_scene_mug_stereo_textured.pcd). That cloud is in the camera's frame
// and we know nothing of where the camera was, so we let the table define the scene frame
// (FrameSource::kTable: z up from the table, x along the camera's view). With a cloud already
// in the scene frame you would use FrameSource::kScene, with a known camera pose kCameraPose.

#include <cstdio>
#include <exception>
#include <string>

#include "tableclear/perception/cloud.hpp"
#include "tableclear/perception/perceive.hpp"

int main(int argc, char** argv) {
  namespace perception = tableclear::perception;
  const std::string path =
      argc > 1 ? argv[1]
               : std::string(TABLECLEAR_DATA_DIR) + "/captures/table_scene_mug_stereo_textured.pcd";
  try {
    // 1. Read the cloud (PCD or PLY; organised clouds keep their image layout, NaN = no depth).
    const perception::Cloud cloud = perception::readCloud(path);
    std::printf("%s: %zu points (%zu with depth)\n", path.c_str(), cloud.size(),
                cloud.finiteCount());

    // 2. Perceive: filter → table plane → points above it → segments → one ObjectModel each.
    //    Every threshold lives in PerceptionOptions; the defaults suit a Kinect-like camera.
    perception::PerceptionInput input;
    input.cloud = &cloud;
    input.frame = perception::FrameSource::kTable;
    const perception::PerceptionResult result =
        perception::perceive(input, perception::PerceptionOptions{});

    // Expected failures (no table, no points) are statuses, not exceptions.
    if (result.status != perception::PerceptionStatus::kOk) {
      std::printf("perception failed: %s (%s)\n", perception::perceptionStatusName(result.status),
                  result.message.c_str());
      return 1;
    }

    // 3. The objects, in the scene frame (metres): centroid and oriented box of each.
    std::printf("%zu objects on the table (%.0f ms)\n", result.objects.size(),
                result.timings.total_ms);
    for (const tableclear::ObjectModel& m : result.objects) {
      std::printf("  %-4s centroid (%6.3f, %6.3f, %6.3f)  box %.3f x %.3f x %.3f  %zu top points\n",
                  m.name.c_str(), m.centroid.x(), m.centroid.y(), m.centroid.z(), m.box.size.x(),
                  m.box.size.y(), m.box.size.z(), m.top_points.size());
    }
  } catch (const std::exception& e) {  // a missing or broken file: InputError says which and why
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
