#include "state_json.hpp"

namespace tableclear::cli {
namespace {

nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::ordered_json stateToJson(const std::string& scene_name, const std::vector<ObjectModel>& models,
                           const geometry::StateResult& result,
                           const std::vector<std::string>& unseen, double models_ms) {
  const symbolic::State& s = result.state;
  auto name = [&](int i) { return s.objects[static_cast<size_t>(i)].name; };
  nlohmann::ordered_json doc;
  doc["format"] = "tableclear-state/1";
  doc["scene"] = scene_name;

  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  nlohmann::ordered_json pushes = nlohmann::ordered_json::array();
  for (size_t i = 0; i < models.size(); ++i) {
    const auto& m = models[i];
    const auto& o = result.objects[i];
    objects.push_back({{"name", m.name},
                       {"graspable", o.grasp.fits},
                       {"width_m", o.grasp.width_m},
                       {"points", m.top_points.size()},
                       {"centroid", vec(m.centroid)},
                       {"top_centroid", vec(m.top_centroid)},
                       {"axis1", vec(m.axis1)},
                       {"axis2", vec(m.axis2)},
                       {"size", vec(m.box.size)},
                       {"grasp_position", vec(o.grasp.pose.translation())}});
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      const auto& p = o.pushes[static_cast<size_t>(d)];
      pushes.push_back({{"object", m.name},
                        {"dir", symbolic::directionName(d)},
                        {"direction", vec(p.direction)},
                        {"length_m", p.length_m},
                        {"cost", p.cost},
                        {"clearance_m", p.clearance_m},
                        {"feasible", p.feasible()},
                        {"status", geometry::pushStatusName(p.status)},
                        {"pushing_position", vec(p.pushing_pose.translation())}});
    }
  }
  doc["objects"] = std::move(objects);

  nlohmann::ordered_json on = nlohmann::ordered_json::array(), bg = nlohmann::ordered_json::array(),
                 bp = nlohmann::ordered_json::array();
  for (const auto& f : s.on) on.push_back({name(f.top), name(f.bottom)});
  for (const auto& f : s.block_grasp) bg.push_back({name(f.blocker), name(f.blocked)});
  for (const auto& f : s.block_push) {
    bp.push_back({name(f.blocker), name(f.pushed), symbolic::directionName(f.dir)});
  }
  doc["facts"] = {{"on", on}, {"block_grasp", bg}, {"block_push", bp}};
  doc["pushes"] = std::move(pushes);
  doc["unseen"] = unseen;
  doc["timings_ms"] = {{"models", models_ms},
                       {"on", result.timings.on_ms},
                       {"block_grasp", result.timings.block_grasp_ms},
                       {"block_push", result.timings.block_push_ms},
                       {"total", models_ms + result.timings.total_ms}};
  return doc;
}

}  // namespace tableclear::cli
