#pragma once
/// \file scene_io.hpp
/// Reading and writing `tableclear-scene/1` JSON files.
///
/// Validation is strict on what is present and lenient on what is not: unknown keys are
/// ignored; missing optional parts (`camera`, `robot`, `bin`, an object's `rpy`, `rgba`, `mass`)
/// get the defaults documented in scene.hpp; anything wrong raises an InputError whose message
/// names the file, the key (as a JSON path, e.g. `objects[2].size[1]`) and what was expected.

#include <cstddef>
#include <string>

#include "tableclear/core/scene.hpp"

namespace tableclear {

/// Limits of a scene file's content (docs/cli.md, "Limits"); a file beyond one is kInvalidContent.
/// They keep hostile files from reaching code that would hang or allocate without bound: the
/// planner handles 64 objects, MuJoCo hangs on positions of 1e308, a 200000-pixel-wide camera
/// allocates 40 GB, and names go into messages and onto the terminal.
constexpr std::size_t kMaxSceneObjects = 64;
constexpr std::size_t kMaxNameBytes = 256;  ///< names: no control characters either
constexpr double kMaxCoordinateM = 100.0;   ///< |x|, |y|, |z| of every position, m
constexpr double kMaxSizeM = 10.0;          ///< sizes, radii, lengths: in (0, 10] m
constexpr int kMaxCameraPixels = 8192;      ///< camera width and height

/// Why `name` is not a valid object name (longer than kMaxNameBytes, or with a control
/// character), or "" when it is. The documents with names (scene, objects/1, state/1) share it.
std::string nameProblem(const std::string& name);

/// Reads and validates a scene file; mesh paths are resolved relative to the file's folder.
/// \throws InputError kFileNotFound, kMalformedFile (not JSON), kInvalidContent (schema).
Scene readScene(const std::string& path);

/// Parses scene JSON text. \param[in] source name used in error messages (a path or "<embedded>")
/// \param[in] base_dir folder that relative mesh paths are resolved against
Scene parseScene(const std::string& json_text, const std::string& source,
                 const std::string& base_dir = ".");

/// Serialises a scene as `tableclear-scene/1` JSON (pretty-printed); parseScene reads it back.
std::string sceneToJson(const Scene& scene);

/// The scene compiled into the library: 7 cluttered objects on the thesis's table, the default
/// for the CLI's main job.
Scene defaultScene();
/// Its JSON text.
const std::string& defaultSceneJson();

}  // namespace tableclear
