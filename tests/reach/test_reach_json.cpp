// The tableclear-reach/1 document: written and read back equal (the text too) for reachable,
// flipped, unreachable and missing actions; bad documents name the JSON path.

#include <string>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/reach/reach_json.hpp"

namespace tableclear::reach {
namespace {

ReachDocument twoObjects() {
  ActionReach flipped;
  flipped.reachable = true;
  flipped.flipped = true;
  flipped.time_ms = 0.8125;
  ActionReach unreachable;
  unreachable.reachable = false;
  unreachable.why = "waypoint 3 (final): not reachable";
  unreachable.time_ms = 2.5;
  ActionReach plain;
  plain.reachable = true;
  plain.time_ms = 0.25;

  ReachDocument doc;
  doc.scene = "two";
  ReachDocumentObject a;
  a.name = "a";
  a.grasp = reachDocumentAction(flipped, 3);
  a.pushes[0] = reachDocumentAction(unreachable, 9);
  a.pushes[2] = reachDocumentAction(plain, 9);  // dir2 and dir4 do not exist
  ReachDocumentObject b;
  b.name = "b";  // too wide to grasp: no grasp
  for (auto& p : b.pushes) p = reachDocumentAction(plain, 9);
  doc.objects = {a, b};
  doc.ik_ms_total = 0.8125 + 2.5 + 5 * 0.25;
  return doc;
}

TEST(ReachJson, WhatIsWrittenIsReadBack) {
  const ReachDocument doc = twoObjects();
  EXPECT_TRUE(doc.objects[0].grasp.flipped);
  EXPECT_TRUE(doc.objects[0].pushes[0].why.size() > 0);
  const std::string text = reachToJson(doc);
  const ReachDocument back = reachFromJson(text, "r.json");
  EXPECT_EQ(back, doc);
  EXPECT_EQ(reachToJson(back), text);
  // What exists says only that; flipped for the reachable, why for the unreachable.
  EXPECT_NE(text.find("\"grasp\": {\n        \"exists\": false\n      }"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("\"flipped\": true"), text.rfind("\"flipped\": true"));
  EXPECT_NE(text.find("\"why\": \"waypoint 3 (final): not reachable\""), std::string::npos);
}

TEST(ReachJson, AnEmptySceneRoundTrips) {
  ReachDocument doc;
  doc.scene = "empty";
  EXPECT_EQ(reachFromJson(reachToJson(doc), "r.json"), doc);
}

TEST(ReachJson, BadDocumentsNameTheJsonPath) {
  const std::string good = reachToJson(twoObjects());
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  struct Case {
    std::string text;
    ExitCode code;
    std::string says;
  };
  const Case cases[] = {
      {replaced("\"dir\": \"dir2\"", "\"dir\": \"dir3\""), ExitCode::kInvalidContent,
       "r.json: objects[0].pushes[1].dir: expected \"dir2\""},
      {replaced("\"why\": \"waypoint 3 (final): not reachable\",", ""), ExitCode::kInvalidContent,
       "r.json: objects[0].pushes[0].why: expected a value (the key is missing)"},
      {replaced("\"reachable\": true", "\"reachable\": 1"), ExitCode::kInvalidContent,
       "r.json: objects[0].grasp.reachable: expected true or false"},
      {replaced("\"waypoints\": 3", "\"waypoints\": -3"), ExitCode::kInvalidContent,
       "r.json: objects[0].grasp.waypoints: expected a count >= 0"},
      {replaced("\"name\": \"b\"", "\"name\": \"\""), ExitCode::kInvalidContent,
       "r.json: objects[1].name: expected a non-empty string"},
      {replaced("\"format\": \"tableclear-reach/1\"", "\"format\": \"tableclear-plan/1\""),
       ExitCode::kInvalidContent, "r.json: format: expected \"tableclear-reach/1\""},
      {replaced("\"ik_ms_total\"", "\"ik_total\""), ExitCode::kInvalidContent,
       "r.json: ik_ms_total: expected a value (the key is missing)"},
      {good.substr(0, good.size() / 2), ExitCode::kMalformedFile, "r.json: not JSON"},
  };
  for (const auto& c : cases) {
    try {
      reachFromJson(c.text, "r.json");
      ADD_FAILURE() << "accepted: " << c.says;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), c.code) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tableclear::reach
