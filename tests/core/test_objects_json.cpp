// The tableclear-objects/1 document: what is written is read back (models rebuilt from their
// points), writing the read document gives the same text, and bad documents name the key.

#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/objects_json.hpp"

namespace tableclear {
namespace {

/// On the document's 0.1 mm grid, so that writing does not move the points.
double onGrid(double v) { return std::round(v * 1e4) / 1e4; }

/// The top of a box (full lengths sx, sy; top at height h) as a grid of points.
std::vector<Eigen::Vector3d> topOfBox(double cx, double cy, double sx, double sy, double h) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 8; ++j) {
      points.emplace_back(onGrid(cx - 0.5 * sx + sx * i / 10.0),
                          onGrid(cy - 0.5 * sy + sy * j / 8.0), onGrid(h));
    }
  }
  return points;
}

ObjectsDocument twoBoxes() {
  ObjectsDocument doc;
  doc.source = "clouds/two boxes.pcd";
  doc.table.outline = {{0.15, -0.5, 0.0}, {1.35, -0.5, 0.0}, {1.35, 0.5, 0.0}, {0.15, 0.5, 0.0}};
  for (const auto& [name, x, y, h] :
       {std::tuple<const char*, double, double, double>{"o0", 0.5, 0.1, 0.06},
        {"o1", 0.62, -0.08, 0.04}}) {
    auto model = buildObjectModel(name, topOfBox(x, y, 0.05, 0.04, h), doc.table);
    EXPECT_TRUE(model.has_value());
    doc.objects.push_back(*model);
  }
  doc.timings = {1.5, 2.25, 30.125, 0.75, 34.625};
  return doc;
}

void expectSameModel(const ObjectModel& a, const ObjectModel& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.top_points, b.top_points);
  EXPECT_EQ(a.projected_points, b.projected_points);
  EXPECT_EQ(a.hull.vertices, b.hull.vertices);
  EXPECT_EQ(a.footprint, b.footprint);
  EXPECT_EQ(a.axis1, b.axis1);
  EXPECT_EQ(a.axis2, b.axis2);
  EXPECT_TRUE(a.box.pose.matrix() == b.box.pose.matrix());
  EXPECT_EQ(a.box.size, b.box.size);
  EXPECT_EQ(a.centroid, b.centroid);
  EXPECT_EQ(a.top_centroid, b.top_centroid);
}

TEST(ObjectsJson, WhatIsWrittenIsReadBack) {
  const ObjectsDocument doc = twoBoxes();
  const std::string text = objectsToJson(doc);
  std::vector<std::string> unseen;
  const ObjectsDocument back = objectsFromJson(text, "o.json", &unseen);
  EXPECT_TRUE(unseen.empty());
  EXPECT_EQ(back.source, doc.source);
  EXPECT_TRUE(back.camera_to_scene.isApprox(doc.camera_to_scene));
  EXPECT_EQ(back.table.normal, doc.table.normal);
  EXPECT_EQ(back.table.d, doc.table.d);
  EXPECT_EQ(back.table.outline, doc.table.outline);
  ASSERT_EQ(back.objects.size(), doc.objects.size());
  for (std::size_t i = 0; i < doc.objects.size(); ++i)
    expectSameModel(back.objects[i], doc.objects[i]);
  EXPECT_EQ(back.timings.filter_ms, doc.timings.filter_ms);
  EXPECT_EQ(back.timings.table_ms, doc.timings.table_ms);
  EXPECT_EQ(back.timings.segment_ms, doc.timings.segment_ms);
  EXPECT_EQ(back.timings.model_ms, doc.timings.model_ms);
  EXPECT_EQ(back.timings.total_ms, doc.timings.total_ms);
  // Written again, the read document is the same text: nothing is lost or reordered.
  EXPECT_EQ(objectsToJson(back), text);
}

TEST(ObjectsJson, CameraPoseAndPointsOffTheGridRoundTripToTheirPrecision) {
  ObjectsDocument doc = twoBoxes();
  doc.camera_to_scene = Pose::Identity();
  doc.camera_to_scene.linear() =
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.2, -1.0, 0.4).normalized()).toRotationMatrix();
  doc.camera_to_scene.translation() = Eigen::Vector3d(0.1, -0.25, 1.125);
  for (auto& p : doc.objects[0].top_points) p.x() += 3.3e-6;  // moved off the grid
  const ObjectsDocument back = objectsFromJson(objectsToJson(doc), "o.json");
  EXPECT_TRUE(back.camera_to_scene.isApprox(doc.camera_to_scene, 1e-12));
  ASSERT_EQ(back.objects.size(), 2u);
  ASSERT_EQ(back.objects[0].top_points.size(), doc.objects[0].top_points.size());
  for (std::size_t i = 0; i < doc.objects[0].top_points.size(); ++i) {
    EXPECT_LE((back.objects[0].top_points[i] - doc.objects[0].top_points[i]).cwiseAbs().maxCoeff(),
              0.5e-4);
  }
}

TEST(ObjectsJson, TheSummariesAreWrittenForReaders) {
  const ObjectsDocument doc = twoBoxes();
  const auto j = nlohmann::json::parse(objectsToJson(doc));
  EXPECT_EQ(j["format"], "tableclear-objects/1");
  EXPECT_EQ(j["source"], doc.source);
  ASSERT_EQ(j["objects"].size(), 2u);
  EXPECT_EQ(j["objects"][1]["name"], "o1");
  EXPECT_EQ(j["objects"][1]["points"], doc.objects[1].top_points.size());
  EXPECT_DOUBLE_EQ(j["objects"][1]["size"][2].get<double>(), doc.objects[1].box.size.z());
  EXPECT_DOUBLE_EQ(j["timings_ms"]["segment"].get<double>(), 30.125);
}

TEST(ObjectsJson, AnObjectWhosePointsMakeNoModelIsUnseen) {
  auto j = nlohmann::json::parse(objectsToJson(twoBoxes()));
  j["objects"][1]["top_points"] = {{0.5, 0.0, 0.05}, {0.51, 0.0, 0.05}};
  std::vector<std::string> unseen;
  const ObjectsDocument back = objectsFromJson(j.dump(), "o.json", &unseen);
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.objects[0].name, "o0");
  ASSERT_EQ(unseen.size(), 1u);
  EXPECT_EQ(unseen[0].rfind("o1: ", 0), 0u) << unseen[0];
}

TEST(ObjectsJson, BadDocumentsNameTheKey) {
  const auto good = nlohmann::json::parse(objectsToJson(twoBoxes()));
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    ExitCode code;
    std::string says;
  };
  const Case cases[] = {
      {[](nlohmann::json& j) { j["format"] = "tableclear-state/1"; }, ExitCode::kInvalidContent,
       "o.json: key 'format': expected \"tableclear-objects/1\""},
      {[](nlohmann::json& j) { j.erase("table"); }, ExitCode::kInvalidContent,
       "o.json: missing key 'table'"},
      {[](nlohmann::json& j) {
         j["table"]["normal"] = {0, 0, 0};
       },
       ExitCode::kInvalidContent, "key 'table.normal': expected a non-zero vector"},
      {[](nlohmann::json& j) { j["objects"][1].erase("top_points"); }, ExitCode::kInvalidContent,
       "o.json: missing key 'objects[1].top_points'"},
      {[](nlohmann::json& j) {
         j["objects"][1]["top_points"][5] = {1, "x", 2};
       },
       ExitCode::kInvalidContent,
       "o.json: key 'objects[1].top_points[5]': expected an array of 3 numbers"},
      {[](nlohmann::json& j) { j["objects"][1]["name"] = "o0"; }, ExitCode::kInvalidContent,
       "key 'objects[1].name': expected a name no other object has"},
      {[](nlohmann::json& j) {
         j["camera_to_scene"]["quaternion_xyzw"] = {0, 0, 0, 0};
       },
       ExitCode::kInvalidContent,
       "key 'camera_to_scene.quaternion_xyzw': expected a non-zero quaternion"},
      {[](nlohmann::json& j) { j["timings_ms"]["table"] = "fast"; }, ExitCode::kInvalidContent,
       "key 'timings_ms.table': expected a number"},
      // Finite but beyond the coordinate cap: it was read, then written back as null (fuzzing).
      {[](nlohmann::json& j) {
         j["table"]["hull"][2] = {0.45341e308, 0.0583, 0.993};
       },
       ExitCode::kInvalidContent, "key 'table.hull[2]': expected numbers within +-100"},
      {[](nlohmann::json& j) { j["table"]["d"] = 1e9; }, ExitCode::kInvalidContent,
       "key 'table.d': expected a number within the coordinate cap"},
  };
  for (const auto& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    try {
      objectsFromJson(j.dump(), "o.json");
      ADD_FAILURE() << "accepted: " << c.says;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), c.code) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
  try {
    objectsFromJson("{\"format\": \"tableclear-objects/1\",", "o.json");
    ADD_FAILURE() << "accepted broken JSON";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kMalformedFile);
    EXPECT_EQ(std::string(e.what()).rfind("o.json: not JSON", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace tableclear

namespace tableclear {

// Every JSON reader parses through parseJson: whatever nlohmann throws becomes an InputError.
TEST(JsonReader, SyntaxErrorsAndOverflowingNumbersAreMalformedFiles) {
  for (const char* text : {"{not json", "[1, 2", "{\"x\": 1e400}", "[-1e999]", ""}) {
    try {
      (void)tableclear::parseJson(text, "d.json");
      ADD_FAILURE() << "parsed: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kMalformedFile) << text;
      EXPECT_EQ(std::string(e.what()).rfind("d.json: ", 0), 0u) << e.what();
    }
  }
  EXPECT_EQ(tableclear::parseJson("{\"x\": 1e300}", "d.json")["x"].get<double>(), 1e300);
  try {
    (void)objectsFromJson("{\"format\": \"tableclear-objects/1\", \"table\": 1e400}", "o.json");
    ADD_FAILURE() << "an overflowing number was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kMalformedFile);
    EXPECT_NE(std::string(e.what()).find("range of a double"), std::string::npos) << e.what();
  }
}

}  // namespace tableclear
