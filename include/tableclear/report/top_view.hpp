#pragma once
/// \file top_view.hpp
/// A picture of a symbolic state seen from above (docs/design.md module `report`): the table, each
/// object's footprint with its name, its four push directions with their lengths, the gripper's
/// footprint at its grasp pose, the blocking relations as arrows and the planned first action
/// highlighted. One drawing, two encodings: SVG (hand-written text) and PNG (rasterised with
/// OpenCV inside this module), so the two show the same content.
///
/// Picture frame: the scene seen from above with the robot at the bottom — scene +x points up
/// the picture, +y to the left (as perception::renderTopViewPng). Lengths in the views are
/// metres in the scene frame; the picture's scale is TopViewOptions::pixels_per_m.
///
/// SVG element names, for tools and tests (NAME = object name, XML-escaped):
///  - `<g id="object-NAME" class="object">`: footprint polygon and name;
///  - `<g id="push-NAME-dirK" class="push [infeasible] [planned]">`: push arrow from the
///    object's centroid, as long as the push (infeasible pushes: a short dashed stub);
///  - `<g id="grasp-NAME" class="grasp [planned]">`: the open gripper's footprint (two fingers
///    and the palm outline); only for objects the gripper fits;
///  - `<g id="block_grasp-B-A" class="relation block_grasp">`, `<g id="block_push-B-A-dirK"
///    class="relation block_push">`, `<g id="on-A-B" class="relation on">`: one arrow per fact,
///    from the blocker (block_*) or the top object (on) to the other; the block_push facts of
///    one (B, A) pair share one arrow labelled with their directions ("d1,d3"): it is drawn in
///    the first fact's group, the others' groups are empty;
///  - `<g id="singulate-NAME" class="singulate [infeasible] [planned]">`: an ambiguous
///    object's singulation push (issue 17), drawn like a push but in its own colour, from the
///    end part it pushes, labelled "sing LENGTH [cCOST]" ("sing x" when infeasible);
///  - `<g id="first-action" class="highlight">`: the plan's first action, when there is a plan.
/// With TopViewOptions::id_prefix every id starts with the prefix (several views in one page).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/error.hpp"
#include "tableclear/core/object_model.hpp"
#include "tableclear/geometry/gripper.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/planner.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::report {

/// One push of an object, on the table plane (scene x, y).
struct PushView {
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit
  double length_m = 0.0;
  int cost = 1;
  bool feasible = true;
  std::string status;  ///< geometry::pushStatusName, or empty
};

/// An ambiguous object's singulation push (issue 17), on the table plane.
struct SingulationView {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< the end part's centroid
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  double length_m = 0.0;
  int cost = 1;
  bool feasible = false;
  std::string status;  ///< geometry::pushStatusName
};

/// The view of object `o`'s singulation; none when it is not ambiguous.
std::optional<SingulationView> singulationView(const geometry::ObjectState& o);

/// One object as drawn.
struct ObjectView {
  std::string name;
  /// Footprint on the table (scene x, y), counter-clockwise: the model's footprint hull, or its
  /// oriented box where only that is known (a state document).
  std::vector<Eigen::Vector2d> outline;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double top_z = 0.0;  ///< height of the top (draw order: lower objects first)
  bool graspable = true;
  Eigen::Vector2d grasp_xy = Eigen::Vector2d::Zero();        ///< the closing point
  Eigen::Vector2d grasp_closing = Eigen::Vector2d::UnitY();  ///< fingers close along this (unit)
  std::array<PushView, symbolic::kNumDirections> pushes;
  std::optional<SingulationView> singulation;  ///< ambiguous objects only
};

/// Everything a top view shows.
struct StateView {
  std::string title;
  /// Table outline (scene x, y), counter-clockwise; empty = not drawn.
  std::vector<Eigen::Vector2d> table_outline;
  std::vector<ObjectView> objects;
  /// Facts (and ik flags), objects by index into `objects`: same order and names.
  symbolic::State state;
  /// The plan to show; its first action is highlighted. Empty = none (or nothing to do).
  std::vector<symbolic::Action> plan;
  /// Why there is no plan (e.g. "unsolvable"), shown in the caption; empty when there is one.
  std::string plan_note;
  geometry::GripperParams gripper;
};

/// The view of a generated state: footprints, grasps and pushes from the models and the
/// result, facts from result.state. No plan.
/// \throws InvalidArgument when models and result.objects differ in size.
StateView stateView(const std::vector<ObjectModel>& models, const TablePlane& table,
                    const geometry::StateResult& result,
                    const geometry::GripperParams& gripper = {});

/// Plans `view.state` with the optimal planner (facts only, no reachability) and stores the
/// plan, or the reason there is none in plan_note.
void planView(StateView& view, const symbolic::PlannerOptions& options = {});

struct TopViewOptions {
  double pixels_per_m = 1500.0;  ///< scale; reduced so that no side exceeds max_side_px
  int max_side_px = 1100;
  double margin_m = 0.06;  ///< around the objects, their pushes and grasps
  bool legend = true;      ///< colour key and caption below the picture
  std::string id_prefix;   ///< prepended to every element id
  void validate() const;   ///< throws InvalidArgument naming the bad field
};

/// The picture as a standalone SVG document (`<svg …>…</svg>`, no XML prolog; inline in HTML
/// as it is).
std::string renderSvg(const StateView& view, const TopViewOptions& options = {});

/// The same picture as PNG bytes.
std::vector<std::uint8_t> renderPng(const StateView& view, const TopViewOptions& options = {});

}  // namespace tableclear::report
