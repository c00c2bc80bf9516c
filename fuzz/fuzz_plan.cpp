// planFromJson (tableclear-plan/1 JSON, symbolic/plan_json.hpp) for a fixed state naming the
// objects of the corpus's plans (data/scenes/default.json and data/scenes/thesis). Property:
// the documented round trip, planFromJson(planToJson(d, s), …, s) == d.
#include "fuzz_common.hpp"
#include "tableclear/geometry/state_json.hpp"
#include "tableclear/symbolic/plan_json.hpp"

namespace {

const tableclear::symbolic::State& fixedState() {
  static const tableclear::symbolic::State state = [] {
    std::string objects;
    for (const char* name :
         {"red_box", "blue_box", "green_cube", "yellow_block", "can", "orange_box", "purple_bar",
          "wood_cube_8cm", "wood_cube_10cm", "wood_rectangle", "rectangle_orange",
          "rectangle_black", "rectangle_green", "o1", "o2", "o3"}) {
      objects += std::string(objects.empty() ? "" : ",") + R"({"name":")" + name + R"("})";
    }
    const std::string json = R"({"format":"tableclear-state/1","objects":[)" + objects +
                             R"(],"facts":{"on":[["red_box","blue_box"]]}})";
    return tableclear::geometry::stateFromJson(json, "<fuzz state>").state;
  }();
  return state;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  const symbolic::State& state = fixedState();
  const std::string input = fuzz::text(data, size);
  symbolic::PlanDocument document;
  if (!fuzz::accepts([&] { document = symbolic::planFromJson(input, "<fuzz>", state); })) {
    return 0;
  }
  const symbolic::PlanDocument again =
      symbolic::planFromJson(symbolic::planToJson(document, state), "<fuzz: written back>", state);
  fuzz::check(again == document, "planFromJson(planToJson(d, s), s) != d");
  return 0;
}
