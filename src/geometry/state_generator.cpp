// State generation (state_generator.hpp): the options' checks and generateState, which runs the
// fact computations (state_on, state_grasp, state_push, state_singulation) in order, timed.
#include "tableclear/geometry/state_generator.hpp"

#include <chrono>
#include <cmath>
#include <set>
#include <string>

#include "state_workspace.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/stopwatch.hpp"

namespace tableclear::geometry {
namespace {

using Clock = std::chrono::steady_clock;

void requireUniqueNames(const std::vector<ObjectModel>& models) {
  std::set<std::string> names;
  for (const auto& m : models) {
    if (!names.insert(m.name).second) {
      throw InvalidArgument("generateState: two object models are named '" + m.name + "'");
    }
  }
}

}  // namespace

void StateOptions::validate() const {
  gripper.validate();
  auto check = [](bool ok, const char* field, double value, const char* expected) {
    if (!ok) {
      throw InvalidArgument(std::string("StateOptions::") + field + " must be " + expected +
                            ", got " + std::to_string(value));
    }
  };
  check(grasp_depth_m >= 0 && grasp_depth_m <= gripper.finger_height_m, "grasp_depth_m",
        grasp_depth_m, "in [0, gripper.finger_height_m]");
  check(grasp_clearance_m >= 0 && std::isfinite(grasp_clearance_m), "grasp_clearance_m",
        grasp_clearance_m, ">= 0");
  check(workspace_radius_m > 0, "workspace_radius_m", workspace_radius_m, "> 0");
  check(workspace_min_radius_m >= 0 && workspace_min_radius_m < workspace_radius_m,
        "workspace_min_radius_m", workspace_min_radius_m, "in [0, workspace_radius_m)");
  check(width_tolerance_m >= 0 && width_tolerance_m < gripper.closing_m, "width_tolerance_m",
        width_tolerance_m, "in [0, gripper.closing_m)");
  check(support_clearance_m >= 0 && std::isfinite(support_clearance_m), "support_clearance_m",
        support_clearance_m, ">= 0");
  check(push_step_m > 1e-4 && std::isfinite(push_step_m), "push_step_m", push_step_m, "> 1e-4");
  check(push_max_length_m >= push_step_m && std::isfinite(push_max_length_m), "push_max_length_m",
        push_max_length_m, ">= push_step_m");
  check(pushing_offset_m >= 0 && std::isfinite(pushing_offset_m), "pushing_offset_m",
        pushing_offset_m, ">= 0");
  check(push_table_clearance_m >= 0, "push_table_clearance_m", push_table_clearance_m, ">= 0");
  check(push_cost_gain > 0 && std::isfinite(push_cost_gain), "push_cost_gain", push_cost_gain,
        "> 0");
  check(push_cost_safe_distance_m >= 0, "push_cost_safe_distance_m", push_cost_safe_distance_m,
        ">= 0");
  check(on_min_fraction > 0 && on_min_fraction <= 1, "on_min_fraction", on_min_fraction,
        "in (0, 1]");
  check(on_min_points >= 1, "on_min_points", on_min_points, ">= 1");
  check(on_height_margin_m >= 0 && std::isfinite(on_height_margin_m), "on_height_margin_m",
        on_height_margin_m, ">= 0");
  check(on_lean_gap_m >= 0 && on_lean_gap_m < 1, "on_lean_gap_m", on_lean_gap_m, "in [0, 1)");
  check(on_lean_min_tilt_deg >= 0 && on_lean_min_tilt_deg <= 90, "on_lean_min_tilt_deg",
        on_lean_min_tilt_deg, "in [0, 90]");
  check(table_margin_m >= 0, "table_margin_m", table_margin_m, ">= 0");
  check(push_tilt_deg >= 0 && push_tilt_deg < 80, "push_tilt_deg", push_tilt_deg, "in [0, 80)");
  check(push_palm_clearance_m >= 0 && std::isfinite(push_palm_clearance_m), "push_palm_clearance_m",
        push_palm_clearance_m, ">= 0");
  check(lift_neighbour_m >= 0 && std::isfinite(lift_neighbour_m), "lift_neighbour_m",
        lift_neighbour_m, ">= 0");
  check(grasp_yaw_step_deg >= 0 && grasp_yaw_step_deg <= 90, "grasp_yaw_step_deg",
        grasp_yaw_step_deg, "in [0, 90]");
  check(grasp_yaw_width_margin_m >= 0 && grasp_yaw_width_margin_m < gripper.opening_m,
        "grasp_yaw_width_margin_m", grasp_yaw_width_margin_m, "in [0, gripper.opening_m)");
  check(grasp_raise_step_m >= 0 && grasp_raise_step_m < gripper.finger_height_m,
        "grasp_raise_step_m", grasp_raise_step_m, "in [0, gripper.finger_height_m)");
  check(grasp_min_finger_overlap_m > 0 && grasp_min_finger_overlap_m <= gripper.finger_height_m,
        "grasp_min_finger_overlap_m", grasp_min_finger_overlap_m,
        "in (0, gripper.finger_height_m]");
  check(ambiguous_width_margin_m >= 0 && std::isfinite(ambiguous_width_margin_m),
        "ambiguous_width_margin_m", ambiguous_width_margin_m, ">= 0");
  check(singulation_margin_m >= 0 && std::isfinite(singulation_margin_m), "singulation_margin_m",
        singulation_margin_m, ">= 0");
  check(singulation_end_fraction > 0 && singulation_end_fraction <= 0.5, "singulation_end_fraction",
        singulation_end_fraction, "in (0, 0.5]");
}

StateResult generateState(const std::vector<ObjectModel>& models, const TablePlane& table,
                          const StateOptions& options) {
  options.validate();
  requireUniqueNames(models);
  const auto t_start = Clock::now();
  detail::Workspace ws(models, table, options);  // grasps of stacked objects are raised below
  const int n = ws.size();

  StateResult result;
  result.objects.resize(static_cast<size_t>(n));
  result.state.objects.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    result.state.objects[static_cast<size_t>(i)].name = models[static_cast<size_t>(i)].name;
    result.state.objects[static_cast<size_t>(i)].grasp_feasible =
        ws.grasps[static_cast<size_t>(i)].fits;
    result.objects[static_cast<size_t>(i)].grasp = ws.grasps[static_cast<size_t>(i)];
  }

  auto t0 = Clock::now();
  const detail::Supports supports = detail::onFacts(ws, &result.state.on);
  detail::raiseGraspsAboveSupports(supports, &ws, &result);
  result.timings.on_ms = msSince(t0);

  t0 = Clock::now();
  detail::graspBlockFacts(supports, &ws, &result);
  result.timings.block_grasp_ms = msSince(t0);

  // block_push(B, A, d), push lengths and costs (thesis Algorithm 4, per-direction BO).
  t0 = Clock::now();
  for (int a = 0; a < n; ++a) {
    auto& info = result.state.objects[static_cast<size_t>(a)];
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      PushInfo& push = result.objects[static_cast<size_t>(a)].pushes[static_cast<size_t>(d)];
      push = detail::evaluatePush(ws, a, d, &result.state.block_push);
      info.push_feasible[static_cast<size_t>(d)] = push.feasible();
      info.push_cost[static_cast<size_t>(d)] = push.cost;
    }
  }
  if (options.singulation) detail::singulationFacts(ws, &result);
  result.timings.block_push_ms = msSince(t0);
  result.timings.total_ms = msSince(t_start);
  result.state.canonicalize();
  return result;
}

}  // namespace tableclear::geometry
