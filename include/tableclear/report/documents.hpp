#pragma once
/// \file documents.hpp
/// Views of the CLI's JSON documents, for `tableclear render`.

#include <string>
#include <vector>

#include "tableclear/report/top_view.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::report {

/// What a JSON document's `format` says it is: "tableclear-scene/1", "tableclear-objects/1",
/// "tableclear-state/1", "tableclear-plan/1", …
/// \throws InputError kMalformedFile (not JSON), kInvalidContent (no string `format`), naming
///   `source`.
std::string documentFormat(const std::string& text, const std::string& source);

/// A `tableclear-state/1` document (`tableclear state --json`) as a view. The document has no
/// footprints, so each object is drawn as its oriented box: `centroid` ± `size`/2 along
/// `axis1`, `axis2`; the grasp at `grasp_position`, fingers closing along `axis2` (the rule of
/// geometry::graspFor); pushes from `pushes[]` (direction, length, cost, feasibility); facts
/// from `facts`. The table is not in the document and is not drawn.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming `source` and the key.
StateView stateViewFromJson(const std::string& text, const std::string& source);

/// A `tableclear-plan/1` document (`tableclear plan --json`): its actions ("(push o1 dir1)",
/// "(grasp o1)") on the objects of `state`, by name.
struct PlanDocument {
  std::string status;  ///< "solved", "unsolvable", "timeout"
  std::vector<symbolic::Action> plan;
  int cost = 0;
};
/// \throws InputError kMalformedFile, kInvalidContent (an action naming an object not in
///   `state`, a bad direction, a malformed action), naming `source` and the key.
PlanDocument planFromJson(const std::string& text, const std::string& source, const symbolic::State& state);

}  // namespace tableclear::report
