#pragma once
/// \file documents.hpp
/// Views of the CLI's JSON documents, for `tableclear render`. The documents are read by the
/// library's readers (core/objects_json.hpp, geometry/state_json.hpp, symbolic/plan_json.hpp),
/// the same ones the CLI uses; this file only turns them into views.

#include <string>

#include "tableclear/geometry/state_json.hpp"
#include "tableclear/report/top_view.hpp"
#include "tableclear/symbolic/plan_json.hpp"

namespace tableclear::report {

/// What a JSON document's `format` says it is: "tableclear-scene/1", "tableclear-objects/1",
/// "tableclear-state/1", "tableclear-plan/1", …
/// \throws InputError kMalformedFile (not JSON), kInvalidContent (no string `format`), naming
///   `source`.
std::string documentFormat(const std::string& text, const std::string& source);

/// A `tableclear-state/1` document (`tableclear state --json`) as a view. The document has no
/// footprints, so each object is drawn as its oriented box: `centroid` ± `size`/2 along
/// `axis1`, `axis2`; the grasp at `grasp_position` (default: the centroid), fingers closing
/// along `axis2` (the rule of geometry::graspFor); pushes from `pushes` (direction, default
/// from the axes; length, default 0; status), their cost and feasibility from the state; facts
/// from the state. A push the document does not list is drawn with status "not in the
/// document". The table is not in the document and is not drawn.
/// \param[in] source the file name, for the title and for messages
/// \throws InputError kInvalidContent naming `source` and the key when an object lacks what
///   the drawing needs (`centroid`, `axis1`, `axis2`, `size`) or its axes are not along the
///   table.
StateView stateView(const geometry::StateDocument& document, const std::string& source);

/// stateView(geometry::stateFromJson(text, source), source).
StateView stateViewFromJson(const std::string& text, const std::string& source);

/// A `tableclear-plan/1` document (`tableclear plan --json`), read as the CLI reads it.
using symbolic::PlanDocument;
using symbolic::planFromJson;

}  // namespace tableclear::report
