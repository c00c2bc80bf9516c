#pragma once
// The `tableclear-state/1` JSON document written by `tableclear state --json`.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tableclear/geometry/state_generator.hpp"

namespace tableclear::cli {

/// \param[in] scene_name name of the scene the state came from
/// \param[in] unseen objects of the scene without a model, with the reason
/// \param[in] models_ms time spent building the object models
nlohmann::ordered_json stateToJson(const std::string& scene_name, const std::vector<ObjectModel>& models,
                           const geometry::StateResult& result,
                           const std::vector<std::string>& unseen, double models_ms);

/// Reads a `tableclear-state/1` document back into the symbolic state (objects, facts, push
/// feasibility and costs; every object in the goal).
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming the key.
symbolic::State stateFromJson(const std::string& text, const std::string& source);

}  // namespace tableclear::cli
