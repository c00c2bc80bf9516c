#pragma once
/// \file reach_json.hpp
/// The `tableclear-reach/1` document: which actions of a scene the arm reaches, as
/// `tableclear reach --json` writes it.
///
/// {"format":"tableclear-reach/1","scene":…,
///  "objects":[{"name":…,
///              "grasp":{"exists":true,"reachable":true,"flipped":false,"waypoints":N,"ik_ms":…},
///              "pushes":[{"exists":true,"reachable":false,"why":…,"waypoints":N,"ik_ms":…,
///                         "dir":"dir1"},…(dir1 … dir4)]}…],
///  "ik_ms_total":…}
///
/// An action that does not exist (the gripper does not fit, the push is infeasible) is
/// {"exists":false}; `flipped` is written for a reachable action, `why` for an unreachable one.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "tableclear/reach/reachability.hpp"
#include "tableclear/symbolic/state.hpp"

namespace tableclear::reach {

/// One action's entry. Only `exists` is meaningful when it is false.
struct ReachDocumentAction {
  bool exists = false;
  bool reachable = false;
  bool flipped = false;  ///< reachable with the gripper turned by π (when reachable)
  std::string why;       ///< when not reachable
  std::size_t waypoints = 0;
  double ik_ms = 0.0;
};

struct ReachDocumentObject {
  std::string name;
  ReachDocumentAction grasp;
  std::array<ReachDocumentAction, symbolic::kNumDirections> pushes;  ///< dir1 … dir4
};

/// The content of a `tableclear-reach/1` document.
struct ReachDocument {
  std::string scene;
  std::vector<ReachDocumentObject> objects;
  double ik_ms_total = 0.0;
};

bool operator==(const ReachDocumentAction& a, const ReachDocumentAction& b);
bool operator==(const ReachDocumentObject& a, const ReachDocumentObject& b);
bool operator==(const ReachDocument& a, const ReachDocument& b);
inline bool operator!=(const ReachDocument& a, const ReachDocument& b) { return !(a == b); }

/// The entry of an action that exists, from its reach query over `waypoints` waypoints.
ReachDocumentAction reachDocumentAction(const ActionReach& reach, std::size_t waypoints);

/// The document's text as `tableclear reach --json` writes it (JSON, two-space indent, a
/// newline at the end).
std::string reachToJson(const ReachDocument& document);

/// Reads a `tableclear-reach/1` document. Every key the writer writes is required (`flipped`
/// only for a reachable action, `why` only for an unreachable one, nothing but `exists` for an
/// action that does not exist), and `pushes` lists dir1 … dir4 in order.
/// reachFromJson(reachToJson(d)) == d for d with the fields that are not meaningful at their
/// defaults.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming `source` and the JSON
///   path (e.g. "r.json: objects[0].pushes[2].dir: expected \"dir3\"").
ReachDocument reachFromJson(const std::string& text, const std::string& source);

}  // namespace tableclear::reach
