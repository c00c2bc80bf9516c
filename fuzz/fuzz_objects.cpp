// objectsFromJson (tableclear-objects/1 JSON, core/objects_json.hpp). Property: what it accepts,
// objectsToJson writes, and that reads back.
#include <vector>

#include "fuzz_common.hpp"
#include "tableclear/core/objects_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  const std::string input = fuzz::text(data, size);
  ObjectsDocument document;
  std::vector<std::string> unseen;
  if (!fuzz::accepts([&] { document = objectsFromJson(input, "<fuzz>", &unseen); })) return 0;
  objectsFromJson(objectsToJson(document), "<fuzz: written back>", &unseen);
  return 0;
}
