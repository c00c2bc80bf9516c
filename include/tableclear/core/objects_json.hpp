#pragma once
/// \file objects_json.hpp
/// The `tableclear-objects/1` document: perceived objects, as `tableclear perceive --json` writes
/// them and `tableclear state --objects` / `tableclear render` read them.
///
/// Besides the summary of each object (centroid, size of its oriented box, point count, axes,
/// box centre) the document carries each object's surface points ("top_points", scene frame,
/// rounded to 0.1 mm): the reader rebuilds every ObjectModel from them with
/// tableclear::buildObjectModel, the recipe perception used, so a state computed from the file
/// equals the one computed in memory up to that rounding. The table is its plane (normal, d) and
/// its convex hull ("hull", points on the plane rounded to 0.1 mm, counter-clockwise seen from
/// above).
///
/// {"format":"tableclear-objects/1","source":…,
///  "camera_to_scene":{"xyz":[…],"quaternion_xyzw":[…]},
///  "table":{"normal":[…],"d":…,"hull":[[x,y,z]…]},
///  "objects":[{"name":…,"centroid":[…],"size":[…],"points":N,"axis1":[…],"axis2":[…],
///              "box_center":[…],"top_points":[[x,y,z]…]}…],
///  "timings_ms":{"filter":…,"table":…,"segment":…,"model":…,"total":…}}

#include <string>
#include <vector>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/pose.hpp"

namespace tableclear {

/// Time spent by each stage of perception (perception::PerceptionTimings), ms.
struct ObjectsTimings {
  double filter_ms = 0.0;
  double table_ms = 0.0;
  double segment_ms = 0.0;
  double model_ms = 0.0;
  double total_ms = 0.0;
};

/// The content of a `tableclear-objects/1` document.
struct ObjectsDocument {
  std::string source;                       ///< the observation the objects came from
  Pose camera_to_scene = Pose::Identity();  ///< the frame perception used
  TablePlane table;
  std::vector<ObjectModel> objects;
  ObjectsTimings timings;
};

/// The document's text as `tableclear perceive --json` writes it (JSON, one-space indent, a
/// newline at the end). Points are rounded to 0.1 mm, everything else is written exactly.
std::string objectsToJson(const ObjectsDocument& document);

/// Reads a `tableclear-objects/1` document and rebuilds its models from their top points.
/// Required: `format`, `table` {`normal`, `d`, `hull`}, `objects` [{`name`, `top_points`}];
/// `source`, `camera_to_scene` and `timings_ms` are read when present (default: empty, identity,
/// zeros); the other per-object keys are summaries and are not read. The table normal is
/// normalised (d with it). objectsFromJson(objectsToJson(d)) gives d back with its points
/// rounded, models rebuilt from them, and camera_to_scene through its quaternion.
/// \param[in] source the file name, for messages
/// \param[out] unseen when given, gets "name: why" for each object of the document whose points
///   make no model (fewer than 3, collinear, on the table); such objects are left out
/// \throws InputError kMalformedFile (not JSON), kInvalidContent naming `source` and the key
///   (e.g. "o.json: key 'objects[2].top_points[5]': expected an array of 3 numbers").
ObjectsDocument objectsFromJson(const std::string& text, const std::string& source,
                                std::vector<std::string>* unseen = nullptr);

}  // namespace tableclear
