// The loop-core consumer of the package test: the closed loop with backends of its own — an
// environment that takes grasped objects away, ground-truth perception and an action checker
// that says yes to everything — through the installed headers and libraries only. consume.cmake
// checks the printed line.

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tableclear/pipeline/backends.hpp"
#include "tableclear/pipeline/loop.hpp"

namespace tc = tableclear;
namespace pipeline = tc::pipeline;

namespace {

class Table : public pipeline::Environment {
 public:
  explicit Table(tc::Scene scene) : scene_(std::move(scene)) {}
  tc::DepthFrame observe() override { return {}; }
  std::optional<tc::Scene> groundTruth() const override { return scene_; }
  pipeline::ExecutionReport execute(const tc::symbolic::Action& action,
                                    const tc::ObjectModel& target,
                                    const std::vector<tc::geometry::Waypoint>&,
                                    const pipeline::ActionReach&) override {
    pipeline::ExecutionReport r;
    auto& objects = scene_.objects;
    const auto it = std::find_if(objects.begin(), objects.end(),
                                 [&](const tc::SceneObject& o) { return o.name == target.name; });
    if (action.kind != tc::symbolic::Action::Kind::kGrasp || it == objects.end()) return r;
    objects.erase(it);
    r.grasp_succeeded = true;
    r.removed = r.moved = {target.name};
    return r;
  }

 private:
  tc::Scene scene_;
};

class Yes : public pipeline::ActionOracle {
 public:
  bool reachable(const tc::symbolic::State&, const tc::symbolic::Action&, std::string*) override {
    last_.reachable = true;
    return true;
  }
  const pipeline::ActionReach& last() const override { return last_; }
  double ikTimeMs() const override { return 0.0; }

 private:
  pipeline::ActionReach last_;
};

class AlwaysYes : public pipeline::ActionChecker {
 public:
  std::unique_ptr<pipeline::ActionOracle> oracleFor(const pipeline::ActionCheckRequest&) override {
    return std::make_unique<Yes>();
  }
};

tc::SceneObject box(const std::string& name, double x, double y) {
  tc::SceneObject o;
  o.name = name;
  o.shape = tc::ShapeType::kBox;
  o.size = {0.05, 0.05, 0.08};
  o.pose = tc::poseFromXyzRpy({x, y, 0.04}, {0, 0, 0});
  return o;
}

}  // namespace

int main() {
  tc::Scene scene;
  scene.objects = {box("a", 0.5, 0.2), box("b", 0.6, 0.0), box("c", 0.5, -0.2)};
  Table table(scene);
  AlwaysYes checker;
  pipeline::LoopOptions options;
  options.perception_source = pipeline::PerceptionSource::kGroundTruth;
  const auto robot = tc::kinematics::RobotModel::barrettWam();
  const pipeline::RunResult run =
      pipeline::runLoop(table, robot, pipeline::Backends{nullptr, &checker, nullptr}, options);
  std::printf("loop core: %s after %d actions\n", pipeline::stopReasonName(run.stop), run.actions);
  return run.success ? 0 : 1;
}
