#pragma once
/// \file state_json.hpp
/// The `tableclear-state/1` document: a generated state as `tableclear state --json` writes it,
/// read by `tableclear plan --state` (its symbolic part) and `tableclear render` (all of it).
///
/// {"format":"tableclear-state/1","scene":"…",
///  "objects":[{"name":…,"graspable":true,"width_m":…,"points":N,"centroid":[…],
///              "top_centroid":[…],"axis1":[…],"axis2":[…],"size":[…],"grasp_position":[…]}…],
///  "facts":{"on":[[top,bottom]…],"block_grasp":[[blocker,blocked]…],
///           "block_push":[[blocker,pushed,"dir1"]…]},
///  "pushes":[{"object":…,"dir":"dir1","direction":[…],"length_m":…,"cost":…,"clearance_m":…,
///             "feasible":true,"status":"feasible",…,"pushing_position":[…]}…],
///  "unseen":["name: reason"…],
///  (an ambiguous object, issue 17, also has "ambiguous":true and "singulation":{"feasible":…,
///   "cost":…,"status":…,"end":±1,"direction":[…],"length_m":…,"clearance_m":…,
///   "pushing_position":[…],"part_centroid":[…]}; neither key is written for the others, so a
///   document without an ambiguous object reads as before)
///  "timings_ms":{"models":…,"on":…,"block_grasp":…,"block_push":…,"total":…}}
///
/// The symbolic content (names, graspable, each push's feasibility and cost, the facts) lives
/// in StateDocument::state alone; the geometric summaries beside it are optional, because a
/// document written by hand for `plan --state` may give names and facts only.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/object_model.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::geometry {

/// The geometry of an ambiguous object's singulation push (its feasibility and cost are in
/// StateDocument::state).
struct StateDocumentSingulation {
  std::optional<std::string> status;  ///< pushStatusName
  std::optional<int> end;             ///< +1 or −1: the end of axis1 whose part is pushed
  std::optional<Eigen::Vector3d> direction;
  std::optional<double> length_m;  ///< ≥ 0
  std::optional<double> clearance_m;
  std::optional<Eigen::Vector3d> pushing_position;
  std::optional<Eigen::Vector3d> part_centroid;
};

/// What a state document says about one object besides its symbolic part (scene frame, m).
struct StateDocumentObject {
  std::optional<double> width_m;      ///< width across the grasp (GraspInfo::width_m)
  std::optional<std::size_t> points;  ///< top points of the model
  std::optional<Eigen::Vector3d> centroid;
  std::optional<Eigen::Vector3d> top_centroid;
  std::optional<Eigen::Vector3d> axis1;
  std::optional<Eigen::Vector3d> axis2;
  std::optional<Eigen::Vector3d> size;  ///< full lengths of the oriented box (≥ 0)
  std::optional<Eigen::Vector3d> grasp_position;
  /// An ambiguous object's singulation (only for one: ObjectInfo::ambiguous).
  std::optional<StateDocumentSingulation> singulation;
};

/// One entry of `pushes`: push `dir` of `object` (its feasibility and cost are in
/// StateDocument::state).
struct StateDocumentPush {
  symbolic::ObjectId object = 0;
  symbolic::DirectionId dir = 0;
  std::optional<Eigen::Vector3d> direction;  ///< unit, on the table
  std::optional<double> length_m;            ///< ≥ 0
  std::optional<double> clearance_m;
  std::optional<std::string> status;  ///< pushStatusName
  std::optional<Eigen::Vector3d> pushing_position;
};

/// `timings_ms` of the document.
struct StateDocumentTimings {
  double models_ms = 0.0;
  double on_ms = 0.0;
  double block_grasp_ms = 0.0;
  double block_push_ms = 0.0;
  double total_ms = 0.0;  ///< models plus state generation
};

/// The content of a `tableclear-state/1` document.
struct StateDocument {
  std::string scene;
  /// Objects (names, graspable = grasp_feasible, push feasibility and costs; every object in the
  /// goal) and the facts on, block_grasp, block_push.
  symbolic::State state;
  std::vector<StateDocumentObject> objects;  ///< one per state.objects, same order
  /// In document order; at most one per object and direction. A push the document does not list
  /// keeps symbolic::ObjectInfo's defaults (feasible, cost 1), as in a PDDL problem without costs.
  std::vector<StateDocumentPush> pushes;
  std::vector<std::string> unseen;  ///< objects without a model, "name: reason"
  StateDocumentTimings timings;
};

bool operator==(const StateDocumentSingulation& a, const StateDocumentSingulation& b);
bool operator==(const StateDocumentObject& a, const StateDocumentObject& b);
bool operator==(const StateDocumentPush& a, const StateDocumentPush& b);
bool operator==(const StateDocumentTimings& a, const StateDocumentTimings& b);
bool operator==(const StateDocument& a, const StateDocument& b);
inline bool operator!=(const StateDocument& a, const StateDocument& b) { return !(a == b); }

/// The document of a generated state: every key filled, pushes per object in direction order.
/// \param[in] models the models the state was generated from (result.objects, same order)
/// \param[in] unseen objects of the scene without a model, with the reason
/// \param[in] models_ms time spent building the models (added to the total)
/// \throws InvalidArgument when models, result.objects and result.state.objects differ
///   in size.
StateDocument stateDocument(const std::string& scene, const std::vector<ObjectModel>& models,
                            const StateResult& result, const std::vector<std::string>& unseen,
                            double models_ms);

/// The document's text as `tableclear state --json` writes it (JSON, two-space indent, a
/// newline at the end); optional keys that are empty are left out.
std::string stateToJson(const StateDocument& document);

/// Reads a `tableclear-state/1` document. Required: `format`, `objects` [{`name`}], and per
/// entry of `pushes` its `object`, `dir` and `cost` (integer ≥ 1); everything else is read when
/// present and checked (3 finite numbers for a position or direction, lengths ≥ 0, booleans for
/// `graspable` and `feasible`). The state is validated and canonicalised, so
/// stateFromJson(stateToJson(d)) == d for a valid d.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming `source` and the JSON
///   path (e.g. "s.json: pushes[3].cost: expected an integer >= 1").
StateDocument stateFromJson(const std::string& text, const std::string& source);

}  // namespace tableclear::geometry
