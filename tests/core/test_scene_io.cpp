// Scene files: the thesis scenes and the embedded default load as written, sceneToJson and
// parseScene are inverses, and every kind of bad input is rejected with a message that names the
// file, the key and what was expected.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/scene_io.hpp"
#include "temp_dir.hpp"

namespace tableclear {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using test::TempDir;

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

/// R = Rz(y) Ry(p) Rx(r), built independently of pose.cpp.
Eigen::Matrix3d expectedRotation(double roll, double pitch, double yaw) {
  auto rx = [](double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return m;
  };
  auto ry = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return m;
  };
  auto rz = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  return rz(yaw) * ry(pitch) * rx(roll);
}

Eigen::Vector3d vec3(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

void expectNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol,
                const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what << "\n" << a << "\nvs\n" << b;
}

void expectScenesEqual(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  expectNear(a.table.center, b.table.center, 0.0, "table.center");
  expectNear(a.table.size, b.table.size, 0.0, "table.size");
  expectNear(a.camera.xyz, b.camera.xyz, 0.0, "camera.xyz");
  expectNear(a.camera.look_at, b.camera.look_at, 0.0, "camera.look_at");
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  EXPECT_EQ(a.camera.fovy_deg, b.camera.fovy_deg);
  expectNear(a.robot.base_xyz, b.robot.base_xyz, 0.0, "robot.base_xyz");
  expectNear(a.robot.base_rpy, b.robot.base_rpy, 0.0, "robot.base_rpy");
  expectNear(a.bin.xyz, b.bin.xyz, 0.0, "bin.xyz");
  expectNear(a.bin.size, b.bin.size, 0.0, "bin.size");
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const SceneObject& x = a.objects[i];
    const SceneObject& y = b.objects[i];
    SCOPED_TRACE("object " + x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.shape, y.shape);
    expectNear(x.size, y.size, 0.0, "size");
    EXPECT_EQ(x.radius, y.radius);
    EXPECT_EQ(x.length, y.length);
    EXPECT_EQ(x.mesh_file, y.mesh_file);
    expectNear(x.mesh_scale, y.mesh_scale, 0.0, "mesh_scale");
    EXPECT_EQ(x.mesh.vertices.size(), y.mesh.vertices.size());
    EXPECT_EQ(x.mesh.triangles.size(), y.mesh.triangles.size());
    expectNear(x.pose.matrix(), y.pose.matrix(), 1e-12, "pose");
    expectNear(x.rgba, y.rgba, 0.0, "rgba");
    EXPECT_EQ(x.mass, y.mass);
  }
}

// ---------------------------------------------------------------------------------------------
// Real files

struct ThesisScene {
  const char* file;
  size_t objects;
  size_t cylinders;
};

TEST(SceneIo, ThesisScenesLoadAsWritten) {
  const ThesisScene scenes[] = {
      {"comparison1.json", 5, 0},
      {"simple3_1.json", 3, 0},
      {"simple4_1.json", 4, 0},
      {"simple5_1.json", 5, 1},
  };
  for (const ThesisScene& expected : scenes) {
    const std::string path = std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/" + expected.file;
    SCOPED_TRACE(path);
    const Scene scene = readScene(path);
    const json raw = json::parse(readTextFile(path));

    EXPECT_EQ(scene.name, raw["name"].get<std::string>());
    ASSERT_EQ(scene.objects.size(), expected.objects);
    size_t cylinders = 0;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      const SceneObject& object = scene.objects[i];
      const json& o = raw["objects"][i];
      SCOPED_TRACE(object.name);
      EXPECT_EQ(object.name, o["name"].get<std::string>());
      EXPECT_EQ(shapeTypeName(object.shape), o["shape"].get<std::string>());
      if (object.shape == ShapeType::kBox) {
        expectNear(object.size, vec3(o["size"]), 0.0, "size");
      } else {
        ASSERT_EQ(object.shape, ShapeType::kCylinder);
        ++cylinders;
        EXPECT_EQ(object.radius, o["radius"].get<double>());
        EXPECT_EQ(object.length, o["length"].get<double>());
      }
      expectNear(object.pose.translation(), vec3(o["xyz"]), 0.0, "xyz");
      const Eigen::Vector3d rpy = vec3(o["rpy"]);
      expectNear(object.pose.linear(), expectedRotation(rpy[0], rpy[1], rpy[2]), 1e-12, "rpy");
      EXPECT_EQ(object.mass, o["mass"].get<double>());
      EXPECT_EQ(object.rgba[0], o["rgba"][0].get<double>());
    }
    EXPECT_EQ(cylinders, expected.cylinders);
    // These files have no camera/robot/bin: the documented defaults apply.
    expectNear(scene.camera.xyz, Camera{}.xyz, 0.0, "camera.xyz");
    EXPECT_EQ(scene.camera.width, Camera{}.width);
    expectNear(scene.bin.size, Bin{}.size, 0.0, "bin.size");
  }
}

TEST(SceneIo, DefaultSceneIsTheDataFile) {
  const std::string file =
      readTextFile(std::string(TABLECLEAR_SOURCE_DIR) + "/data/scenes/default.json");
  EXPECT_EQ(defaultSceneJson(), file);
  const Scene scene = defaultScene();
  EXPECT_EQ(scene.name, "default7");
  ASSERT_EQ(scene.objects.size(), 7u);
  EXPECT_EQ(scene.objects[0].name, "red_box");
  EXPECT_EQ(scene.objects[4].shape, ShapeType::kCylinder);
  EXPECT_EQ(scene.camera.xyz.x(), 0.6);  // differs from Camera's default: read, not defaulted
  expectNear(scene.objects[3].pose.linear(), expectedRotation(0, 0, 1.2), 1e-12, "rpy");
}

TEST(SceneIo, ReadSceneMissingFile) {
  try {
    readScene("/nonexistent/dir/scene.json");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kFileNotFound);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.json"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Round trip and defaults

TEST(SceneIo, RoundTripDefaultScene) {
  const Scene scene = defaultScene();
  const std::string text = sceneToJson(scene);
  expectScenesEqual(parseScene(text, "round-trip"), scene);
  // And again: rpy -> rotation -> rpy may move the last bits of an angle, never the pose.
  expectScenesEqual(parseScene(sceneToJson(parseScene(text, "1")), "2"), scene);
}

TEST(SceneIo, RoundTripRandomScenes) {
  TempDir dir;
  writeFile(dir.file("tri.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-3.0, 3.0);
  std::uniform_real_distribution<double> positive(0.01, 2.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Scene scene;
    scene.name = "random " + std::to_string(trial) + " \"quoted\" ünï";
    scene.table.center = {any(rng), any(rng)};
    scene.table.size = {positive(rng), positive(rng)};
    scene.camera.xyz = {any(rng), any(rng), 1.0 + positive(rng)};
    scene.camera.look_at = {any(rng), any(rng), 0.0};
    scene.camera.width = 1 + trial;
    scene.camera.height = 2 + trial;
    scene.camera.fovy_deg = 1.0 + 178.0 * unit(rng);
    scene.robot.base_xyz = {any(rng), any(rng), any(rng)};
    scene.robot.base_rpy = {any(rng), any(rng), any(rng)};
    scene.bin.xyz = {any(rng), any(rng), any(rng)};
    scene.bin.size = {positive(rng), positive(rng), positive(rng)};
    for (int k = 0; k < 4; ++k) {
      SceneObject o;
      o.name = "o" + std::to_string(k);
      o.shape = static_cast<ShapeType>(k % 3);
      if (o.shape == ShapeType::kBox) o.size = {positive(rng), positive(rng), positive(rng)};
      if (o.shape == ShapeType::kCylinder) {
        o.radius = positive(rng);
        o.length = positive(rng);
      }
      if (o.shape == ShapeType::kMesh) {
        o.mesh_file = "tri.obj";
        o.mesh_scale = {positive(rng), positive(rng), positive(rng)};
        o.mesh = loadMesh(dir.file("tri.obj"));
      }
      // |pitch| < 1.5: gimbal lock has its own test below.
      o.pose = poseFromXyzRpy({any(rng), any(rng), any(rng)}, {any(rng), any(rng) / 2.0, any(rng)});
      o.rgba = {unit(rng), unit(rng), unit(rng), unit(rng)};
      o.mass = positive(rng);
      scene.objects.push_back(o);
    }
    expectScenesEqual(parseScene(sceneToJson(scene), "round-trip", dir.path().string()), scene);
  }
}

// At pitch = ±90° roll and yaw are not unique, but the pose written must still be the pose read:
// the scene file is the ground truth that perception and planning are scored against.
TEST(SceneIo, RoundTripAtAndNearGimbalLock) {
  const double half_pi = std::acos(0.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  const double pitches[] = {half_pi, -half_pi, half_pi - 1e-7, -half_pi + 1e-5, half_pi - 1e-3};
  Scene scene;
  scene.name = "gimbal";
  for (int k = 0; k < 50; ++k) {
    SceneObject o;
    o.name = "o" + std::to_string(k);
    o.size = {0.1, 0.2, 0.3};
    o.pose = poseFromXyzRpy({0.5, 0.0, 0.1}, {angle(rng), pitches[k % 5], angle(rng)});
    scene.objects.push_back(o);
  }
  expectScenesEqual(parseScene(sceneToJson(scene), "gimbal"), scene);
}

const char* const kMinimal = R"({
  "format": "tableclear-scene/1",
  "name": "minimal",
  "table": {"center": [0.5, 0.1], "size": [1, 2]},
  "objects": [
    {"name": "a", "shape": "box", "size": [0.1, 0.2, 0.3], "xyz": [0.5, 0, 0.15]},
    {"name": "b", "shape": "cylinder", "radius": 0.02, "length": 0.1, "xyz": [0.6, 0, 0.05]}
  ]
})";

TEST(SceneIo, DefaultsForMissingOptionalParts) {
  const Scene scene = parseScene(kMinimal, "minimal.json");
  EXPECT_EQ(scene.name, "minimal");
  expectNear(scene.table.center, Eigen::Vector2d(0.5, 0.1), 0.0, "table.center");
  expectNear(scene.table.size, Eigen::Vector2d(1, 2), 0.0, "table.size");
  const Camera camera;
  expectNear(scene.camera.xyz, camera.xyz, 0.0, "camera.xyz");
  expectNear(scene.camera.look_at, camera.look_at, 0.0, "camera.look_at");
  EXPECT_EQ(scene.camera.width, 640);
  EXPECT_EQ(scene.camera.height, 480);
  EXPECT_EQ(scene.camera.fovy_deg, 45.0);
  expectNear(scene.robot.base_xyz, Eigen::Vector3d::Zero(), 0.0, "robot.base_xyz");
  expectNear(scene.robot.base_rpy, Eigen::Vector3d::Zero(), 0.0, "robot.base_rpy");
  expectNear(scene.bin.xyz, Eigen::Vector3d(0.4, -0.75, 0.0), 0.0, "bin.xyz");
  expectNear(scene.bin.size, Eigen::Vector3d(0.3, 0.3, 0.2), 0.0, "bin.size");
  ASSERT_EQ(scene.objects.size(), 2u);
  for (const SceneObject& o : scene.objects) {
    expectNear(o.pose.linear(), Eigen::Matrix3d::Identity(), 0.0, "rpy");
    expectNear(o.rgba, Eigen::Vector4d(0.6, 0.6, 0.6, 1.0), 0.0, "rgba");
    EXPECT_EQ(o.mass, 0.1);
  }
  EXPECT_EQ(scene.objects[1].radius, 0.02);

  // A camera with only some keys keeps the defaults of the others.
  json j = json::parse(kMinimal);
  j["camera"] = {{"fovy_deg", 60}, {"width", 320.0}};
  const Scene partial = parseScene(j.dump(), "partial.json");
  EXPECT_EQ(partial.camera.fovy_deg, 60.0);
  EXPECT_EQ(partial.camera.width, 320);
  EXPECT_EQ(partial.camera.height, 480);
  expectNear(partial.camera.xyz, camera.xyz, 0.0, "camera.xyz");

  // An empty objects array is a valid (already clear) scene.
  j["objects"] = json::array();
  EXPECT_TRUE(parseScene(j.dump(), "empty.json").objects.empty());
}

TEST(SceneIo, UnknownKeysAreIgnored) {
  json j = json::parse(kMinimal);
  j["comment"] = "anything";
  j["future_section"] = {{"x", {1, 2, 3}}};
  j["table"]["colour"] = "oak";
  j["objects"][0]["friction"] = 0.5;
  j["objects"][0]["radius"] = -1;  // meaningless for a box, so not checked
  j["camera"] = {{"exposure", "auto"}};
  j["bin"] = {{"material", nullptr}};
  expectScenesEqual(parseScene(j.dump(), "extra.json"), parseScene(kMinimal, "minimal.json"));
}

TEST(SceneIo, MeshObjectsLoadScaledRelativeToTheSceneFile) {
  TempDir dir;
  fs::create_directories(dir.path() / "meshes");
  writeFile(dir.file("meshes/unit.obj"),
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  json j = json::parse(kMinimal);
  j["objects"].push_back({{"name", "m1"},
                          {"shape", "mesh"},
                          {"mesh", "meshes/unit.obj"},
                          {"scale", {0.1, 0.2, 0.3}},
                          {"xyz", {0.5, 0.2, 0}}});
  j["objects"].push_back({{"name", "m2"},
                          {"shape", "mesh"},
                          {"mesh", "meshes/unit.obj"},
                          {"scale", 0.05},
                          {"xyz", {0.5, -0.2, 0}}});
  j["objects"].push_back(
      {{"name", "m3"}, {"shape", "mesh"}, {"mesh", "meshes/unit.obj"}, {"xyz", {0.7, -0.2, 0}}});
  writeFile(dir.file("scene.json"), j.dump(2));

  const Scene scene = readScene(dir.file("scene.json"));
  ASSERT_EQ(scene.objects.size(), 5u);
  const SceneObject& m1 = scene.objects[2];
  EXPECT_EQ(m1.shape, ShapeType::kMesh);
  EXPECT_EQ(m1.mesh_file, "meshes/unit.obj");
  expectNear(m1.mesh_scale, Eigen::Vector3d(0.1, 0.2, 0.3), 0.0, "scale");
  ASSERT_EQ(m1.mesh.vertices.size(), 8u);
  ASSERT_EQ(m1.mesh.triangles.size(), 12u);
  expectNear(m1.mesh.bounds().max(), Eigen::Vector3d(0.1, 0.2, 0.3), 1e-15, "bounds");
  expectNear(scene.objects[3].mesh_scale, Eigen::Vector3d::Constant(0.05), 0.0, "scale");
  expectNear(scene.objects[3].mesh.bounds().max(), Eigen::Vector3d::Constant(0.05), 1e-15, "b");
  expectNear(scene.objects[4].mesh_scale, Eigen::Vector3d::Ones(), 0.0, "default scale");

  // Round trip keeps the reference, not an inline copy.
  const std::string text = sceneToJson(scene);
  EXPECT_NE(text.find("meshes/unit.obj"), std::string::npos);
  expectScenesEqual(parseScene(text, "rt", dir.path().string()), scene);
}

// ---------------------------------------------------------------------------------------------
// Bad input

struct BadCase {
  std::string label;
  std::function<void(json&)> edit;  // applied to kMinimal
  ExitCode code;
  std::vector<std::string> must_contain;
};

TEST(SceneIo, BadInputNamesFileKeyAndExpectation) {
  const std::vector<BadCase> cases = {
      {"missing table",
       [](json& j) { j.erase("table"); },
       ExitCode::kInvalidContent,
       {"bad.json: table: missing"}},
      {"missing table.size",
       [](json& j) { j["table"].erase("size"); },
       ExitCode::kInvalidContent,
       {"table.size: missing"}},
      {"table size zero",
       [](json& j) { j["table"]["size"][1] = 0; },
       ExitCode::kInvalidContent,
       {"table.size[1]: expected a number in (0, 10] (m), got 0"}},
      {"missing objects",
       [](json& j) { j.erase("objects"); },
       ExitCode::kInvalidContent,
       {"objects: missing"}},
      {"objects not an array",
       [](json& j) {
         j["objects"] = {{"a", 1}};
       },
       ExitCode::kInvalidContent,
       {"objects: expected an array, got an object"}},
      {"missing name",
       [](json& j) { j["objects"][0].erase("name"); },
       ExitCode::kInvalidContent,
       {"objects[0].name: missing"}},
      {"empty name",
       [](json& j) { j["objects"][1]["name"] = ""; },
       ExitCode::kInvalidContent,
       {"objects[1].name: expected a non-empty string"}},
      {"string size",
       [](json& j) { j["objects"][0]["size"] = "big"; },
       ExitCode::kInvalidContent,
       {"objects[0] (\"a\").size: expected an array of 3 numbers in (0, 10] (m), got the string "
        "\"big\""}},
      {"short size",
       [](json& j) {
         j["objects"][0]["size"] = {0.1, 0.2};
       },
       ExitCode::kInvalidContent,
       {"objects[0] (\"a\").size:", "got an array of 2 elements"}},
      {"negative size",
       [](json& j) { j["objects"][0]["size"][2] = -0.05; },
       ExitCode::kInvalidContent,
       {"bad.json: objects[0] (\"a\").size[2]: expected a number in (0, 10] (m), got -0.05"}},
      {"boolean coordinate",
       [](json& j) { j["objects"][0]["xyz"][0] = true; },
       ExitCode::kInvalidContent,
       {"objects[0] (\"a\").xyz[0]: expected a number in [-100, 100] (m), got true"}},
      {"zero radius",
       [](json& j) { j["objects"][1]["radius"] = 0; },
       ExitCode::kInvalidContent,
       {"objects[1] (\"b\").radius: expected a number in (0, 10] (m), got 0"}},
      {"missing length",
       [](json& j) { j["objects"][1].erase("length"); },
       ExitCode::kInvalidContent,
       {"objects[1] (\"b\").length: missing"}},
      {"unknown shape",
       [](json& j) { j["objects"][1]["shape"] = "sphere"; },
       ExitCode::kInvalidContent,
       {"objects[1] (\"b\").shape: expected \"box\", \"cylinder\" or \"mesh\"", "\"sphere\""}},
      {"missing xyz",
       [](json& j) { j["objects"][1].erase("xyz"); },
       ExitCode::kInvalidContent,
       {"objects[1] (\"b\").xyz: missing"}},
      {"wrong format tag",
       [](json& j) { j["format"] = "tableclear-scene/2"; },
       ExitCode::kInvalidContent,
       {"format: expected \"tableclear-scene/1\", got the string \"tableclear-scene/2\""}},
      {"missing format",
       [](json& j) { j.erase("format"); },
       ExitCode::kInvalidContent,
       {"format: missing"}},
      {"duplicate names",
       [](json& j) { j["objects"][1]["name"] = "a"; },
       ExitCode::kInvalidContent,
       {"objects[1] (\"a\").name: expected a unique", "objects[0]"}},
      {"rgba above 1",
       [](json& j) {
         j["objects"][1]["rgba"] = {0.5, 1.5, 0.5, 1};
       },
       ExitCode::kInvalidContent,
       {"objects[1] (\"b\").rgba[1]: expected a number in [0, 1], got 1.5"}},
      {"zero mass",
       [](json& j) { j["objects"][0]["mass"] = 0; },
       ExitCode::kInvalidContent,
       {"objects[0] (\"a\").mass: expected a number > 0"}},
      {"camera width zero",
       [](json& j) {
         j["camera"] = {{"width", 0}};
       },
       ExitCode::kInvalidContent,
       {"camera.width: expected an integer", "got 0"}},
      {"camera width fraction",
       [](json& j) {
         j["camera"] = {{"width", 640.5}};
       },
       ExitCode::kInvalidContent,
       {"camera.width: expected an integer", "got 640.5"}},
      {"camera fovy 180",
       [](json& j) {
         j["camera"] = {{"fovy_deg", 180}};
       },
       ExitCode::kInvalidContent,
       {"camera.fovy_deg: expected a number in (0, 180), got 180"}},
      {"camera looks at itself",
       [](json& j) {
         j["camera"] = {{"xyz", {1, 2, 3}}, {"look_at", {1, 2, 3}}};
       },
       ExitCode::kInvalidContent,
       {"camera.look_at"}},
      {"bin size negative",
       [](json& j) {
         j["bin"] = {{"size", {0.3, -0.3, 0.2}}};
       },
       ExitCode::kInvalidContent,
       {"bin.size[1]: expected a number in (0, 10] (m), got -0.3"}},
      {"robot not an object",
       [](json& j) {
         j["robot"] = {1, 2};
       },
       ExitCode::kInvalidContent,
       {"robot: expected an object"}},
      {"mesh file missing",
       [](json& j) {
         j["objects"].push_back(
             {{"name", "m"}, {"shape", "mesh"}, {"mesh", "no_such.obj"}, {"xyz", {0, 0, 0}}});
       },
       ExitCode::kFileNotFound,
       {"bad.json: objects[2] (\"m\").mesh: ", "no_such.obj"}},
      {"mesh scale zero",
       [](json& j) {
         j["objects"].push_back({{"name", "m"},
                                 {"shape", "mesh"},
                                 {"mesh", "x.obj"},
                                 {"scale", 0},
                                 {"xyz", {0, 0, 0}}});
       },
       ExitCode::kInvalidContent,
       {"objects[2] (\"m\").scale: expected a number > 0, got 0"}},
      {"top level array",
       [](json& j) { j = json::array({1}); },
       ExitCode::kInvalidContent,
       {"bad.json: (top level): expected an object"}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.label);
    json j = json::parse(kMinimal);
    c.edit(j);
    try {
      parseScene(j.dump(2), "bad.json", "/nonexistent");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(static_cast<int>(e.code()), static_cast<int>(c.code)) << e.what();
      for (const std::string& part : c.must_contain) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "message: " << e.what() << "\nmissing: " << part;
      }
    }
  }
}

/// Replaces the first occurrence of `from` in kMinimal.
std::string minimalWith(const std::string& from, const std::string& to) {
  std::string text = kMinimal;
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

std::string errorOf(const std::string& text, ExitCode expected_code) {
  try {
    parseScene(text, "bad.json");
  } catch (const InputError& e) {
    EXPECT_EQ(static_cast<int>(e.code()), static_cast<int>(expected_code)) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

TEST(SceneIo, NotJsonIsMalformedWithLineAndColumn) {
  // Object a, with "0.15]" closing its xyz, is on line 6; replace that z by a NaN literal.
  const std::string nan = errorOf(minimalWith("0.15]", "NaN]"), ExitCode::kMalformedFile);
  EXPECT_NE(nan.find("bad.json:6:"), std::string::npos) << nan;
  EXPECT_NE(nan.find("non-finite"), std::string::npos) << nan;
  EXPECT_NE(nan.find("objects[0].xyz[2]"), std::string::npos) << nan;

  const std::string inf = errorOf(minimalWith("0.15]", "-Infinity]"), ExitCode::kMalformedFile);
  EXPECT_NE(inf.find("non-finite"), std::string::npos) << inf;

  const std::string big = errorOf(minimalWith("0.02", "1e999"), ExitCode::kMalformedFile);
  EXPECT_NE(big.find("1e999"), std::string::npos) << big;
  EXPECT_NE(big.find("non-finite"), std::string::npos) << big;
  EXPECT_NE(big.find("objects[1].radius"), std::string::npos) << big;

  // Exact position: line 2, column 12 is the N.
  const std::string pos = errorOf("{\n  \"a\": [1, NaN]\n}", ExitCode::kMalformedFile);
  EXPECT_EQ(pos.rfind("bad.json:2:12: a[1]: ", 0), 0u) << pos;

  const std::string big_pos = errorOf("{\n  \"a\": [1, 1e999]\n}", ExitCode::kMalformedFile);
  EXPECT_EQ(big_pos.rfind("bad.json:2:12: a[1]: number 1e999", 0), 0u) << big_pos;

  const std::string text = kMinimal;
  const std::string truncated = errorOf(text.substr(0, text.size() / 2), ExitCode::kMalformedFile);
  EXPECT_EQ(truncated.rfind("bad.json:", 0), 0u) << truncated;
  EXPECT_NE(truncated.find("not valid JSON"), std::string::npos) << truncated;

  const std::string empty = errorOf("", ExitCode::kMalformedFile);
  EXPECT_NE(empty.find("bad.json:1:1: not valid JSON"), std::string::npos) << empty;

  const std::string comma = errorOf("{\"format\": \"x\",}", ExitCode::kMalformedFile);
  EXPECT_NE(comma.find("not valid JSON"), std::string::npos) << comma;
}

TEST(SceneIo, ReadSceneNamesThePath) {
  TempDir dir;
  writeFile(dir.file("broken.json"), minimalWith("0.02", "-0.02"));
  try {
    readScene(dir.file("broken.json"));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInvalidContent);
    EXPECT_EQ(
        std::string(e.what()).rfind(dir.file("broken.json") + ": objects[1] (\"b\").radius", 0), 0u)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// io.hpp

std::vector<std::string> listFolder(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Io, WriteFileAtomicallyWritesAndReplaces) {
  TempDir dir;
  const std::string path = dir.file("out.json");
  writeFileAtomically(path, "first");
  EXPECT_EQ(readTextFile(path), "first");
  const std::string binary("a\0b\nc", 5);
  writeFileAtomically(path, binary);
  EXPECT_EQ(readTextFile(path), binary);
  writeFileAtomically(path, "");
  EXPECT_EQ(readTextFile(path), "");
  EXPECT_EQ(listFolder(dir.path()), std::vector<std::string>{"out.json"});  // no temporaries
}

TEST(Io, WriteFileAtomicallyFailsCleanly) {
  TempDir dir;
  const std::string missing = dir.file("no_such_folder/out.json");
  try {
    writeFileAtomically(missing, "x");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kOutputError);
    EXPECT_EQ(std::string(e.what()).rfind("cannot write " + missing + ": ", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(listFolder(dir.path()).empty());

  // The target is a folder: the temporary is made, the rename fails, and it must be removed.
  fs::create_directories(dir.path() / "taken");
  EXPECT_THROW(writeFileAtomically(dir.file("taken"), "x"), InputError);
  EXPECT_EQ(listFolder(dir.path()), std::vector<std::string>{"taken"});
  EXPECT_TRUE(fs::is_empty(dir.path() / "taken"));
}

TEST(Io, ReadTextFileErrors) {
  TempDir dir;
  try {
    readTextFile(dir.file("absent.txt"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kFileNotFound);
    EXPECT_NE(std::string(e.what()).find(dir.file("absent.txt")), std::string::npos);
  }
  try {
    readTextFile(dir.path().string());
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kFileNotFound);
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tableclear
