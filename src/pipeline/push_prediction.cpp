// The push predictor (push_prediction.hpp): K rollout worlds per set of objects a push may
// touch, the push rolled out in each of them, and the prediction read from their outcomes.
#include "tableclear/pipeline/push_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tableclear/core/error.hpp"
#include "tableclear/core/parallel.hpp"
#include "tableclear/core/splitmix.hpp"
#include "tableclear/sim/world.hpp"
#include "tableclear/symbolic/backtracking.hpp"

namespace tableclear::pipeline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint32_t sampleSeed(std::uint32_t iteration_seed, int sample) {
  SplitMix64 r((static_cast<std::uint64_t>(iteration_seed) << 20) ^
               static_cast<std::uint64_t>(sample + 1) * 0x51ED27ull);
  return static_cast<std::uint32_t>(r.next());
}

std::vector<int> supportsOf(const symbolic::State& s) {
  std::vector<int> on(s.objects.size(), -1);
  for (const symbolic::On& f : s.on) on[static_cast<std::size_t>(f.top)] = f.bottom;
  return on;
}

sim::SimOptions rolloutSimOptions(const PredictionOptions& o, SplitMix64* rng, int sample) {
  sim::SimOptions sim;
  sim.settle_steps = o.settle_steps;
  sim.dwell_s = o.dwell_s;
  sim.settle_after_s = o.settle_after_s;
  sim.timestep_s = o.timestep_s;
  sim.speed_mps = o.push_speed_mps;
  sim.accel_mps2 = o.accel_mps2;
  sim.max_constraints = 1000;  // a small world: a small arena (sim::SimOptions)
  sim.max_contacts = 300;
  sim.object_friction =
      sample > 0 ? o.friction * rng->uniform(1.0 - o.friction_spread, 1.0 + o.friction_spread)
                 : o.friction;
  return sim;
}

/// The push's waypoints, with pre-push and post-push 3 cm above the pushing and final poses
/// instead of the executed lift height: the same contact, a fraction of the simulated time.
std::vector<geometry::Waypoint> rolloutWaypoints(const geometry::PushInfo& push,
                                                 const TablePlane& table,
                                                 const geometry::WaypointOptions& options) {
  std::vector<geometry::Waypoint> w = geometry::pushWaypoints(push, table, options);
  const Eigen::Vector3d up = 0.03 * table.normal;
  w.front().pose = w[1].pose;
  w.front().pose.translation() += up;
  w.back().pose = w[3].pose;
  w.back().pose.translation() += up;
  return w;
}

/// `m` moved rigidly in the table plane by `delta` (its rotation about the table normal and
/// its translation along the table): points, hull, footprint, axes (sign rule of
/// ObjectModel::axis1 kept), box and centroids.
ObjectModel movedModel(const ObjectModel& m, const Pose& delta) {
  const Eigen::Vector3d x = delta.linear() * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(x.y(), x.x());
  Pose planar = Pose::Identity();
  planar.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d anchor = m.centroid;
  const Eigen::Vector3d moved_anchor = delta * anchor;
  planar.translation() =
      Eigen::Vector3d(moved_anchor.x(), moved_anchor.y(), anchor.z()) - planar.linear() * anchor;
  ObjectModel out = m;
  for (auto& p : out.top_points) p = planar * p;
  for (auto& p : out.projected_points) p = planar * p;
  for (auto& p : out.hull.vertices) p = planar * p;
  for (auto& p : out.footprint) p = planar * p;
  out.axis1 = planar.linear() * m.axis1;
  out.axis2 = planar.linear() * m.axis2;
  out.box.pose = planar * m.box.pose;
  if (out.axis1.x() < -1e-9 || (std::abs(out.axis1.x()) <= 1e-9 && out.axis1.y() < 0)) {
    out.axis1 = -out.axis1;
    out.axis2 = -out.axis2;
    out.box.pose.linear().col(0) *= -1.0;
    out.box.pose.linear().col(1) *= -1.0;
  }
  out.centroid = planar * m.centroid;
  out.top_centroid = planar * m.top_centroid;
  return out;
}

bool outsideWorkspace(const Eigen::Vector3d& p, const geometry::StateOptions& s) {
  if (!(s.workspace_radius_m < kInf) && s.workspace_min_radius_m <= 0) return false;
  const double r = (p - s.workspace_center).head<2>().norm();
  return r > s.workspace_radius_m || r < s.workspace_min_radius_m;
}

}  // namespace

void PredictionOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InvalidArgument(std::string("PredictionOptions::") + what);
  };
  require(rollouts >= 1, "rollouts must be >= 1");
  require(threads >= 0, "threads must be >= 0");
  require(friction > 0 && std::isfinite(friction), "friction must be > 0");
  require(friction_spread >= 0 && friction_spread < 1, "friction_spread must be in [0, 1)");
  require(density_kg_m3 > 0 && std::isfinite(density_kg_m3), "density_kg_m3 must be > 0");
  require(mass_min_kg > 0 && mass_max_kg >= mass_min_kg, "mass_min_kg/mass_max_kg: 0 < min <= max");
  require(mass_spread >= 0 && mass_spread < 1, "mass_spread must be in [0, 1)");
  require(position_sigma_m >= 0 && yaw_sigma_deg >= 0, "position_sigma_m, yaw_sigma_deg >= 0");
  require(footprint_inflation_m >= 0 && footprint_inflation_m < 0.02,
          "footprint_inflation_m must be in [0, 0.02)");
  require(grasp_footprint_inflation_m >= 0 && grasp_footprint_inflation_m < 0.02,
          "grasp_footprint_inflation_m must be in [0, 0.02)");
  require(grasp_position_sigma_m >= 0 && grasp_yaw_sigma_deg >= 0,
          "grasp_position_sigma_m, grasp_yaw_sigma_deg >= 0");
  require(grasp_lifted_fraction > 0 && grasp_lifted_fraction <= 1,
          "grasp_lifted_fraction must be in (0, 1]");
  require(grasp_neighbour_tolerance_m > 0, "grasp_neighbour_tolerance_m must be > 0");
  require(involved_margin_m >= 0, "involved_margin_m must be >= 0");
  require(max_footprint_vertices >= 3, "max_footprint_vertices must be >= 3");
  require(moved_threshold_m > 0, "moved_threshold_m must be > 0");
  require(unclearable_cost >= 0 && lost_cost >= 0 && out_of_workspace_cost >= 0,
          "unclearable_cost, lost_cost, out_of_workspace_cost must be >= 0");
  require(timestep_s > 0 && timestep_s <= 0.01 && push_speed_mps > 0 && accel_mps2 > 0,
          "timestep_s must be in (0, 0.01], push_speed_mps and accel_mps2 > 0");
  require(settle_steps >= 0 && dwell_s >= 0 && settle_after_s >= 0,
          "settle_steps, dwell_s, settle_after_s must be >= 0");
}

// ---------------------------------------------------------------------------------------------
// The predictor: K worlds, built on first use, each with its start saved.

struct PushPredictor::Worlds {
  std::vector<std::size_t> members;  ///< the view's objects simulated (indices, ascending)
  bool grasp = false;                ///< perturbed for grasps (PredictionOptions::grasp_*)
  std::vector<std::unique_ptr<sim::World>> world;  ///< one per sample
  std::vector<sim::WorldState> start;
  std::vector<std::vector<sim::ObjectPose>> start_poses;
  std::vector<std::vector<std::vector<Eigen::Vector3d>>> prisms;  ///< per sample, object frames
  std::string error;
};

PushPredictor::PushPredictor(const std::vector<ObjectModel>& objects, const TablePlane& table,
                             const geometry::StateResult& state,
                             const geometry::StateOptions& state_options,
                             const geometry::WaypointOptions& waypoints,
                             const PredictionOptions& options, std::uint32_t iteration_seed,
                             const symbolic::State* goal)
    : objects_(objects),
      table_(table),
      state_(state),
      state_options_(state_options),
      waypoints_(waypoints),
      options_(options),
      seed_(iteration_seed),
      goal_(goal) {}

PushPredictor::~PushPredictor() = default;

std::string PushPredictor::notReady(const Worlds& w) const {
  if (!w.error.empty()) return w.error;
  if (options_.stop()) return kStoppedByTheCaller;
  return {};
}

PushPredictor::Worlds& PushPredictor::worldsFor(const std::vector<std::size_t>& members,
                                                bool grasp) {
  for (const auto& w : worlds_)
    if (w->members == members && w->grasp == grasp) return *w;
  worlds_.push_back(std::make_unique<Worlds>());
  Worlds& w = *worlds_.back();
  w.members = members;
  w.grasp = grasp;
  PredictionOptions options = options_;
  if (grasp) {
    options.footprint_inflation_m = options_.grasp_footprint_inflation_m;
    options.position_sigma_m = options_.grasp_position_sigma_m;
    options.yaw_sigma_deg = options_.grasp_yaw_sigma_deg;
  }
  const auto K = static_cast<std::size_t>(options_.rollouts);
  w.world.resize(K);
  w.start.resize(K);
  w.start_poses.resize(K);
  w.prisms.resize(K);
  std::vector<ObjectModel> models;
  for (std::size_t i : members) models.push_back(objects_[i]);
  std::vector<int> on;
  const std::vector<int> all_on = supportsOf(state_.state);
  for (std::size_t i : members) {
    const int below = all_on[i];
    const auto it = std::find(members.begin(), members.end(), static_cast<std::size_t>(below));
    on.push_back(below >= 0 && it != members.end() ? static_cast<int>(it - members.begin()) : -1);
  }
  try {
    parallelFor(K, options_.threads, [&](std::size_t kk) {
      const int k = static_cast<int>(kk);
      const std::uint32_t s = sampleSeed(seed_, k);
      SplitMix64 rng(s ^ 0xA5A5A5A5u);
      std::vector<std::vector<Eigen::Vector3d>> prisms;
      const Scene scene = rolloutScene(models, table_, on, options, s, k, &prisms);
      w.world[kk] = std::make_unique<sim::World>(scene, rolloutSimOptions(options_, &rng, k));
      w.start[kk] = w.world[kk]->saveState();
      w.start_poses[kk] = w.world[kk]->objects();
      // Solid vertices in each object's frame, to follow them where the push takes them.
      for (std::size_t i = 0; i < prisms.size(); ++i) {
        const Pose inv = scene.objects[i].pose.inverse();
        for (auto& v : prisms[i]) v = inv * v;
      }
      w.prisms[kk] = std::move(prisms);
    });
  } catch (const std::exception& e) {
    w.error = std::string("the rollout world could not be built: ") + e.what();
  }
  return w;
}

std::vector<std::size_t> PushPredictor::involved(std::size_t object,
                                                 const Eigen::Vector2d& to) const {
  // The objects the action may touch: near the target's swept path (its footprint's radius
  // plus theirs plus a margin), the target's stack, and what stands on or under those.
  auto radius = [](const ObjectModel& m) { return 0.5 * m.box.size.head<2>().norm(); };
  const ObjectModel& t = objects_[object];
  const Eigen::Vector2d a = t.centroid.head<2>();
  const Eigen::Vector2d& b = to;
  std::vector<char> in(objects_.size(), 0);
  in[object] = 1;
  for (std::size_t j = 0; j < objects_.size(); ++j) {
    const Eigen::Vector2d p = objects_[j].centroid.head<2>();
    const double u =
        std::clamp((p - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
    const double d = (p - (a + u * (b - a))).norm();
    if (d <= radius(t) + radius(objects_[j]) + options_.involved_margin_m) in[j] = 1;
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (const symbolic::On& f : state_.state.on) {
      const auto top = static_cast<std::size_t>(f.top), bottom = static_cast<std::size_t>(f.bottom);
      if (in[top] || in[bottom]) in[top] = in[bottom] = 1;
    }
  }
  std::vector<std::size_t> members;
  for (std::size_t j = 0; j < in.size(); ++j)
    if (in[j]) members.push_back(j);
  return members;
}

std::vector<ObjectModel> PushPredictor::predictedModels(const Worlds& w, std::size_t k,
                                                        const sim::ActionOutcome& out,
                                                        PushPrediction* pred,
                                                        RolloutTally* tally) const {
  std::vector<ObjectModel> predicted;
  bool fell = false, left_ws = false, left_view = false;
  int lost = 0, out_of_ws = 0;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const auto it = std::find(w.members.begin(), w.members.end(), i);
    if (it == w.members.end()) {  // not simulated: where it was
      predicted.push_back(objects_[i]);
      continue;
    }
    const auto m = static_cast<std::size_t>(it - w.members.begin());
    const sim::ObjectPose& before = w.start_poses[k][m];
    const Pose& after = out.objects[m].after;
    const Pose delta = after * before.pose.inverse();
    const Eigen::Vector3d moved = delta * objects_[i].centroid - objects_[i].centroid;
    if (moved.norm() > options_.moved_threshold_m) pred->p_moved[i] += 1.0;
    pred->mean_displacement[i] += moved;
    const Eigen::Vector3d com = after * (before.pose.inverse() * before.com);
    const bool off = out.objects[m].placement_after != sim::Placement::kOnTable ||
                     !table_.containsProjection(com);
    bool unseen = false;
    if (state_options_.in_view) {
      for (const auto& v : w.prisms[k][m])
        if (!state_options_.in_view(after * v)) unseen = true;
    }
    if (off || unseen) {
      fell = fell || off;
      left_view = left_view || unseen;
      ++lost;
      continue;
    }
    if (outsideWorkspace(com, state_options_)) {
      left_ws = true;
      ++out_of_ws;
    }
    predicted.push_back(moved.norm() > 1e-4 ? movedModel(objects_[i], delta) : objects_[i]);
  }
  tally->lost_any += fell || left_ws || left_view ? 1 : 0;
  tally->fell += fell ? 1 : 0;
  tally->left_workspace += left_ws ? 1 : 0;
  tally->left_view += left_view ? 1 : 0;
  tally->cost += options_.lost_cost * lost + options_.out_of_workspace_cost * out_of_ws;
  return predicted;
}

double PushPredictor::predictedCost(const std::vector<ObjectModel>& predicted,
                                    const std::string& target, RolloutTally* tally) const {
  // Generated afresh, with the view's goal (objects dropped from it stay dropped).
  geometry::StateResult s = geometry::generateState(predicted, table_, state_options_);
  for (auto& o : s.state.objects) {
    const symbolic::State& goal = goal_ ? *goal_ : state_.state;
    const auto it = std::find_if(goal.objects.begin(), goal.objects.end(),
                                 [&o](const symbolic::ObjectInfo& v) { return v.name == o.name; });
    o.in_goal = it != goal.objects.end() && it->in_goal;
  }
  for (std::size_t i = 0; i < s.state.objects.size(); ++i) {
    if (s.state.objects[i].name != target) continue;
    symbolic::State g = s.state;
    if (symbolic::applyAction(g, symbolic::Action::grasp(static_cast<symbolic::ObjectId>(i))))
      ++tally->graspable;
  }
  return costToGo(s.state, options_.unclearable_cost);
}

PushPrediction PushPredictor::predict(symbolic::ObjectId object, symbolic::DirectionId dir) {
  PushPrediction pred;
  pred.push = symbolic::Action::push(object, dir);
  const std::size_t n = objects_.size();
  pred.p_moved.assign(n, 0.0);
  pred.mean_displacement.assign(n, Eigen::Vector3d::Zero());
  const int K = options_.rollouts;
  const auto target = static_cast<std::size_t>(object);
  const geometry::PushInfo& push = state_.objects[target].pushes[static_cast<std::size_t>(dir)];
  const Eigen::Vector2d to =
      objects_[target].centroid.head<2>() + (push.length_m + 0.03) * push.direction.head<2>();
  Worlds& w = worldsFor(involved(target, to), false);
  pred.error = notReady(w);
  if (!pred.error.empty()) return pred;
  const std::vector<geometry::Waypoint> waypoints = rolloutWaypoints(push, table_, waypoints_);
  std::vector<sim::ActionOutcome> outcomes(static_cast<std::size_t>(K));
  try {
    parallelFor(static_cast<std::size_t>(K), options_.threads, [&](std::size_t kk) {
      w.world[kk]->restoreState(w.start[kk]);
      w.world[kk]->setStop(options_.stop);
      outcomes[kk] = w.world[kk]->rolloutPush(waypoints);
    });
  } catch (const std::exception& e) {
    pred.error = std::string("a rollout failed: ") + e.what();
    return pred;
  }
  for (const sim::ActionOutcome& o : outcomes) {
    if (o.status == sim::ActionStatus::kStopped) {
      pred.error = kStoppedByTheCaller;  // no prediction: the rollouts were cut short
      return pred;
    }
  }
  rollouts_ += K;
  RolloutTally tally;
  for (int k = 0; k < K; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    pred.predicted.push_back(predictedModels(w, kk, outcomes[kk], &pred, &tally));
    tally.cost += predictedCost(pred.predicted.back(), objects_[target].name, &tally);
  }
  const double k = static_cast<double>(K);
  pred.rollouts = K;
  pred.p_target_graspable = tally.graspable / k;
  pred.p_fell = tally.fell / k;
  pred.p_left_workspace = tally.left_workspace / k;
  pred.p_left_view = tally.left_view / k;
  pred.risk = tally.lost_any / k;
  for (std::size_t i = 0; i < n; ++i) {
    pred.p_moved[i] /= k;
    pred.mean_displacement[i] /= k;
  }
  pred.expected_cost_to_go = tally.cost / k;
  return pred;
}

GraspPrediction PushPredictor::predictGrasp(symbolic::ObjectId object) {
  GraspPrediction pred;
  pred.object = object;
  const auto target = static_cast<std::size_t>(object);
  if (target >= objects_.size() || target >= state_.objects.size()) {
    pred.error = "no object " + std::to_string(object);
    return pred;
  }
  const geometry::GraspInfo& grasp = state_.objects[target].grasp;
  if (!grasp.fits) {
    pred.error = "the gripper does not fit " + objects_[target].name;
    return pred;
  }
  Worlds& w = worldsFor(involved(target, objects_[target].centroid.head<2>()), true);
  pred.error = notReady(w);
  if (!pred.error.empty()) return pred;
  const std::vector<geometry::Waypoint> waypoints =
      geometry::graspWaypoints(grasp, table_, waypoints_);
  const double lift = table_.signedDistance(waypoints[2].pose.translation()) -
                      table_.signedDistance(waypoints[1].pose.translation());
  const auto K = static_cast<std::size_t>(options_.rollouts);
  std::vector<sim::ActionOutcome> outcomes(K);
  try {
    parallelFor(K, options_.threads, [&](std::size_t kk) {
      w.world[kk]->restoreState(w.start[kk]);
      w.world[kk]->setStop(options_.stop);
      outcomes[kk] = w.world[kk]->rolloutGrasp(waypoints);
    });
  } catch (const std::exception& e) {
    pred.error = std::string("a rollout failed: ") + e.what();
    return pred;
  }
  const auto member = static_cast<std::size_t>(
      std::find(w.members.begin(), w.members.end(), target) - w.members.begin());
  int lifted = 0, clean = 0;
  for (std::size_t k = 0; k < K; ++k) {
    const sim::ActionOutcome& out = outcomes[k];
    if (out.status == sim::ActionStatus::kStopped) {
      pred.error = kStoppedByTheCaller;
      return pred;
    }
    bool up = false;
    double neighbour = 0.0;
    for (std::size_t m = 0; m < w.members.size(); ++m) {
      const sim::ObjectPose& before = w.start_poses[k][m];
      const Eigen::Vector3d com = out.objects[m].after * (before.pose.inverse() * before.com);
      if (m == member) {
        up = out.objects[m].placement_after == sim::Placement::kOnTable &&
             table_.signedDistance(com) - table_.signedDistance(before.com) >=
                 options_.grasp_lifted_fraction * lift;
      } else {
        neighbour = std::max(neighbour, (com - before.com).norm());
      }
    }
    pred.max_neighbour_moved_m = std::max(pred.max_neighbour_moved_m, neighbour);
    lifted += up ? 1 : 0;
    clean += up && neighbour <= options_.grasp_neighbour_tolerance_m ? 1 : 0;
  }
  rollouts_ += options_.rollouts;
  pred.rollouts = options_.rollouts;
  pred.p_lifted = lifted / static_cast<double>(K);
  pred.p_clean = clean / static_cast<double>(K);
  return pred;
}

// ---------------------------------------------------------------------------------------------
// The loop's outcome predictor: a PushPredictor per view.

PhysicsPredictor::PhysicsPredictor(PredictionOptions options) : options_(std::move(options)) {
  options_.validate();
}

std::unique_ptr<PushOutcomes> PhysicsPredictor::forView(const PredictionRequest& request) {
  if (!request.objects || !request.table || !request.state)
    throw InvalidArgument("PhysicsPredictor: a request needs its objects, table and state");
  PredictionOptions o = options_;
  o.unclearable_cost = request.unclearable_cost;
  // The seed of issue 18's runs: (PredictionOptions::seed, LoopOptions::seed, iteration), the
  // last two combined by the loop in the request.
  const std::uint32_t seed = options_.seed * 2246822519u + request.seed;
  return std::make_unique<PushPredictor>(*request.objects, *request.table, *request.state,
                                         request.state_options, request.waypoints, o, seed,
                                         request.goal);
}

}  // namespace tableclear::pipeline
