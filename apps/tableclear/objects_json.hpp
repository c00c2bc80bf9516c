#pragma once
// The `tableclear-objects/1` JSON document written by `tableclear perceive --json` and read by
// `tableclear state --objects`.
//
// Besides the summary of each object (centroid, size of its oriented box, point count) the
// document carries each object's surface points ("top_points", scene frame, rounded to 0.1 mm):
// the reader rebuilds every ObjectModel from them with tableclear::buildObjectModel, the recipe
// perception used, so a state computed from the file equals the one computed in memory up to
// that rounding. The table is its plane (normal, d) and its convex hull ("hull", points on the
// plane, counter-clockwise seen from above).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tableclear/core/object_model.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::cli {

/// \param[in] source the input the objects were perceived from (for the reader's messages)
nlohmann::ordered_json objectsToJson(const perception::PerceptionResult& result, const std::string& source);

struct PerceivedObjects {
  TablePlane table;
  std::vector<ObjectModel> models;
  std::vector<std::string> unseen;  ///< objects of the file that could not be rebuilt, with why
};

/// Reads a `tableclear-objects/1` document and rebuilds its models.
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming the key.
PerceivedObjects objectsFromJson(const std::string& text, const std::string& source);

}  // namespace tableclear::cli
