// parseScene (tableclear-scene/1 JSON, core/scene_io.hpp). Property: a scene it accepts is
// within the documented limits, and sceneToJson of it reads back.
#include "fuzz_common.hpp"
#include "tableclear/core/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  const std::string input = fuzz::text(data, size);
  Scene scene;
  // Mesh paths resolve against a folder that does not exist: the harness reads no other file.
  if (!fuzz::accepts(
          [&] { scene = parseScene(input, "<fuzz>", "/nonexistent/tableclear-fuzz"); })) {
    return 0;
  }
  fuzz::check(scene.objects.size() <= kMaxSceneObjects, "more than kMaxSceneObjects objects");
  for (const auto& object : scene.objects) {
    fuzz::check(nameProblem(object.name).empty(), "an accepted name that nameProblem refuses");
  }
  parseScene(sceneToJson(scene), "<fuzz: written back>", "/nonexistent/tableclear-fuzz");
  return 0;
}
