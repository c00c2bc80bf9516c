// The tableclear-state/1 document: a generated state is written and read back equal (the text
// too), a hand-written document with names and facts only is a state, and bad documents name
// the JSON path.

#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/state_json.hpp"

namespace tableclear::geometry {
namespace {

using test::box;
using test::sceneOf;

struct Generated {
  PerfectPerceptionResult seen;
  StateResult result;
  StateDocument doc;
};

Generated generate(const Scene& scene) {
  Generated g;
  g.seen = perceiveGroundTruth(scene);
  g.result = generateState(g.seen.models, g.seen.table);
  g.doc = stateDocument(scene.name, g.seen.models, g.result, g.seen.unseen, 1.25);
  return g;
}

TEST(StateJson, AGeneratedStateIsReadBackEqual) {
  // The default scene has every kind of fact (a stack, touching neighbours) and infeasible pushes.
  const Generated g = generate(defaultScene());
  ASSERT_FALSE(g.result.state.on.empty());
  ASSERT_FALSE(g.result.state.block_grasp.empty());
  ASSERT_FALSE(g.result.state.block_push.empty());
  const std::string text = stateToJson(g.doc);
  const StateDocument back = stateFromJson(text, "s.json");
  EXPECT_EQ(back, g.doc);
  EXPECT_EQ(back.state, g.result.state);
  ASSERT_EQ(back.pushes.size(), 4 * g.seen.models.size());
  EXPECT_EQ(back.pushes[5].status,
            std::string(pushStatusName(g.result.objects[1].pushes[1].status)));
  EXPECT_EQ(back.timings.total_ms, 1.25 + g.result.timings.total_ms);
  EXPECT_EQ(stateToJson(back), text);
}

TEST(StateJson, UnseenObjectsAndAnEmptySceneRoundTrip) {
  // "under" is hidden below "lid": perfect perception reports it unseen.
  Generated g = generate(sceneOf({box("under", 0.5, 0.0, {0.04, 0.04, 0.04}),
                                  box("lid", 0.5, 0.0, {0.12, 0.12, 0.02}, 0.0, 0.04)},
                                 "hidden"));
  ASSERT_EQ(g.doc.unseen.size(), 1u);
  EXPECT_EQ(stateFromJson(stateToJson(g.doc), "s.json"), g.doc);
  const Generated empty = generate(sceneOf({}, "empty"));
  EXPECT_EQ(stateFromJson(stateToJson(empty.doc), "s.json"), empty.doc);
}

TEST(StateJson, NamesAndFactsAloneAreAState) {
  const StateDocument d = stateFromJson(R"J({"format":"tableclear-state/1",
      "objects":[{"name":"a"},{"name":"b","graspable":false}],
      "facts":{"on":[["a","b"]],"block_push":[["a","b","dir3"]]},
      "pushes":[{"object":"b","dir":"dir2","cost":7,"feasible":false}]})J",
                                        "hand.json");
  ASSERT_EQ(d.state.numObjects(), 2);
  EXPECT_TRUE(d.state.objects[0].grasp_feasible);
  EXPECT_FALSE(d.state.objects[1].grasp_feasible);
  EXPECT_EQ(d.state.objects[1].push_cost[1], 7);
  EXPECT_FALSE(d.state.objects[1].push_feasible[1]);
  EXPECT_TRUE(d.state.objects[1].push_feasible[0])
      << "a push not listed keeps ObjectInfo's default";
  EXPECT_EQ(d.state.on.size(), 1u);
  EXPECT_EQ(d.state.block_push.size(), 1u);
  EXPECT_FALSE(d.objects[0].centroid.has_value());
  EXPECT_FALSE(d.pushes[0].length_m.has_value());
  // Written and read again it is the same document (absent keys stay absent).
  EXPECT_EQ(stateFromJson(stateToJson(d), "again.json"), d);
}

TEST(StateJson, BadDocumentsNameTheJsonPath) {
  const auto good = nlohmann::json::parse(stateToJson(generate(defaultScene()).doc));
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string says;
  };
  const Case cases[] = {
      {[](nlohmann::json& j) { j["format"] = 1; },
       "s.json: format: expected \"tableclear-state/1\""},
      {[](nlohmann::json& j) { j.erase("objects"); }, "s.json: objects: expected an array"},
      {[](nlohmann::json& j) { j["objects"][0]["name"] = 1; },
       "s.json: objects[0].name: expected a string"},
      {[](nlohmann::json& j) { j["objects"][2]["name"] = j["objects"][1]["name"]; },
       "s.json: objects[2].name: expected a unique non-empty name"},
      {[](nlohmann::json& j) {
         j["objects"][1]["centroid"] = {0, 0};
       },
       "s.json: objects[1].centroid: expected an array of 3 numbers"},
      {[](nlohmann::json& j) { j["objects"][1]["size"][2] = -0.1; },
       "s.json: objects[1].size: expected non-negative lengths"},
      {[](nlohmann::json& j) { j["objects"][3]["graspable"] = "yes"; },
       "s.json: objects[3].graspable: expected true or false"},
      {[](nlohmann::json& j) {
         j["facts"]["on"] =
             nlohmann::json::array({nlohmann::json::array({"nobody", j["objects"][0]["name"]})});
       },
       "s.json: facts.on[0][0]: expected the name of an object"},
      {[](nlohmann::json& j) { j["facts"]["block_push"][0][2] = "dir5"; },
       "s.json: facts.block_push[0][2]: expected \"dir1\" … \"dir4\""},
      {[](nlohmann::json& j) { j["pushes"][3].erase("cost"); },
       "s.json: pushes[3].cost: expected an integer >= 1"},
      {[](nlohmann::json& j) { j["pushes"][6]["length_m"] = -1; },
       "s.json: pushes[6].length_m: expected a length >= 0"},
      {[](nlohmann::json& j) { j["pushes"][4]["dir"] = j["pushes"][5]["dir"]; },
       "s.json: pushes[5]: expected one entry per object and direction (pushes[4] is the same "
       "push)"},
      {[](nlohmann::json& j) { j["unseen"] = {3}; }, "s.json: unseen[0]: expected a string"},
      {[](nlohmann::json& j) { j["timings_ms"]["on"] = "slow"; },
       "s.json: timings_ms.on: expected a number"},
      {[](nlohmann::json& j) {
         const auto a = j["objects"][0]["name"];
         j["facts"]["on"] = nlohmann::json::array({nlohmann::json::array({a, a})});
       },
       "s.json: State: "},
  };
  for (const auto& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    try {
      stateFromJson(j.dump(), "s.json");
      ADD_FAILURE() << "accepted: " << c.says;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kInvalidContent) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
  try {
    stateFromJson("[1, 2", "s.json");
    ADD_FAILURE() << "accepted broken JSON";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kMalformedFile);
    EXPECT_EQ(std::string(e.what()).rfind("s.json: not JSON", 0), 0u) << e.what();
  }
}

TEST(StateJson, AnAmbiguousObjectAndItsSingulationRoundTrip) {
  const Scene scene = sceneOf(
      {box("pair", 0.6, 0.0, {0.10, 0.09, 0.06}), box("single", 0.6, 0.3, {0.05, 0.09, 0.06})});
  const PerfectPerceptionResult seen = perceiveGroundTruth(scene);
  StateOptions options;
  options.singulation = true;
  const StateResult result = generateState(seen.models, seen.table, options);
  ASSERT_TRUE(result.state.objects[0].ambiguous);
  const StateDocument doc = stateDocument(scene.name, seen.models, result, seen.unseen, 0.0);
  const std::string text = stateToJson(doc);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["objects"][0]["ambiguous"], true);
  EXPECT_EQ(j["objects"][0]["singulation"]["feasible"], true);
  EXPECT_EQ(j["objects"][0]["singulation"]["status"], "feasible");
  EXPECT_EQ(j["objects"][0]["singulation"]["end"], 1);
  EXPECT_FALSE(j["objects"][1].contains("ambiguous"));  // written only when true
  EXPECT_FALSE(j["objects"][1].contains("singulation"));
  const StateDocument back = stateFromJson(text, "s.json");
  EXPECT_EQ(back, doc);
  EXPECT_EQ(back.state, result.state);
  EXPECT_EQ(stateToJson(back), text);
  // A singulation for an object that is not ambiguous is refused.
  nlohmann::json bad = j;
  bad["objects"][1]["singulation"] = {{"feasible", true}, {"cost", 2}};
  try {
    stateFromJson(bad.dump(), "s.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: objects[1].singulation"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tableclear::geometry
