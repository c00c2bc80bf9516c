// stateFromJson (tableclear-state/1 JSON, geometry/state_json.hpp). Property: the documented
// round trip, stateFromJson(stateToJson(d)) == d, for every document it accepts.
#include "fuzz_common.hpp"
#include "tableclear/geometry/state_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  const std::string input = fuzz::text(data, size);
  geometry::StateDocument document;
  if (!fuzz::accepts([&] { document = geometry::stateFromJson(input, "<fuzz>"); })) return 0;
  const geometry::StateDocument again =
      geometry::stateFromJson(geometry::stateToJson(document), "<fuzz: written back>");
  fuzz::check(again == document, "stateFromJson(stateToJson(d)) != d");
  return 0;
}
