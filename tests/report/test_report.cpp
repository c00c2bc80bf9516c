// The report module: top views (SVG elements per object and per fact, the PNG of the same
// drawing, the state-document reader) and the run report (sections, images, summary).

#include <cstdint>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/sim_environment.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/report/documents.hpp"
#include "tableclear/report/run_report.hpp"
#include "tableclear/report/top_view.hpp"

namespace tableclear::report {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos;
       p = text.find(what, p + what.size()))
    ++n;
  return n;
}

struct Generated {
  PerfectPerceptionResult seen;
  geometry::StateResult result;
  StateView view;
};

Generated generate(const Scene& scene) {
  Generated g;
  g.seen = perceiveGroundTruth(scene);
  g.result = geometry::generateState(g.seen.models, g.seen.table);
  g.view = stateView(g.seen.models, g.seen.table, g.result);
  planView(g.view);
  return g;
}

/// Width and height from a PNG's IHDR chunk; {0, 0} if it is no PNG.
std::pair<int, int> pngSize(const std::vector<std::uint8_t>& png) {
  static const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (png.size() < 24 || !std::equal(sig, sig + 8, png.begin())) return {0, 0};
  auto be32 = [&](std::size_t i) {
    return static_cast<int>((png[i] << 24) | (png[i + 1] << 16) | (png[i + 2] << 8) | png[i + 3]);
  };
  return {be32(16), be32(20)};
}

int svgAttr(const std::string& svg, const std::string& attr) {
  std::smatch m;
  if (!std::regex_search(svg, m, std::regex("<svg[^>]* " + attr + "=\"([0-9]+)\""))) return -1;
  return std::stoi(m[1]);
}

TEST(TopView, DefaultSceneHasOneElementPerObjectPushGraspAndFact) {
  const Generated g = generate(defaultScene());
  const symbolic::State& s = g.result.state;
  ASSERT_EQ(s.numObjects(), 7);
  // The default scene has every kind of relation: the test counts something real.
  ASSERT_GT(s.on.size(), 0u);
  ASSERT_GT(s.block_grasp.size(), 0u);
  ASSERT_GT(s.block_push.size(), 0u);
  const std::string svg = renderSvg(g.view);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"object\""), 7u);
  for (const auto& o : s.objects) {
    EXPECT_EQ(count(svg, "id=\"object-" + o.name + "\""), 1u) << o.name;
    for (int d = 1; d <= 4; ++d)
      EXPECT_EQ(count(svg, "id=\"push-" + o.name + "-dir" + std::to_string(d) + "\""), 1u);
  }
  EXPECT_EQ(count(svg, "class=\"relation on\""), s.on.size());
  EXPECT_EQ(count(svg, "class=\"relation block_grasp\""), s.block_grasp.size());
  EXPECT_EQ(count(svg, "class=\"relation block_push\""), s.block_push.size());
  for (const auto& f : s.block_grasp) {
    const std::string id = "id=\"block_grasp-" +
                           s.objects[static_cast<std::size_t>(f.blocker)].name + "-" +
                           s.objects[static_cast<std::size_t>(f.blocked)].name + "\"";
    EXPECT_EQ(count(svg, id), 1u) << id;
  }
  for (const auto& f : s.on) {
    const std::string id = "id=\"on-" + s.objects[static_cast<std::size_t>(f.top)].name + "-" +
                           s.objects[static_cast<std::size_t>(f.bottom)].name + "\"";
    EXPECT_EQ(count(svg, id), 1u) << id;
  }
  std::size_t pushes = 0, infeasible = 0, graspable = 0;
  for (std::size_t i = 0; i < g.result.objects.size(); ++i) {
    graspable += g.result.objects[i].grasp.fits ? 1 : 0;
    for (const auto& p : g.result.objects[i].pushes) {
      ++pushes;
      infeasible += p.feasible() ? 0 : 1;
    }
  }
  EXPECT_EQ(count(svg, "class=\"push"), pushes);
  EXPECT_EQ(count(svg, "class=\"push infeasible"), infeasible);
  EXPECT_EQ(count(svg, "class=\"grasp"), graspable);
  // The plan's first action is highlighted, and only it.
  ASSERT_FALSE(g.view.plan.empty());
  const symbolic::Action first = g.view.plan.front();
  const std::string name = s.objects[static_cast<std::size_t>(first.object)].name;
  EXPECT_EQ(count(svg, "id=\"first-action\""), 1u);
  EXPECT_EQ(count(svg, "planned\""), 1u);
  if (first.kind == symbolic::Action::Kind::kGrasp) {
    EXPECT_NE(svg.find("id=\"grasp-" + name + "\" class=\"grasp planned\""), std::string::npos)
        << svg;
  } else {
    EXPECT_NE(svg.find("id=\"push-" + name + "-" + symbolic::directionName(first.dir) +
                       "\" class=\"push planned\""),
              std::string::npos);
  }
  EXPECT_NE(svg.find(symbolic::toString(first, s)), std::string::npos)
      << "the caption names the plan";
}

TEST(TopView, TouchingPairBlocksBothGraspsAndNamesAreEscaped) {
  // 5 mm apart: each open gripper hits the other box.
  const Scene scene = test::sceneOf({test::box("a&b", 0.55, 0.0325, {0.08, 0.06, 0.05}),
                                     test::box("c", 0.55, -0.0325, {0.08, 0.06, 0.07})});
  const Generated g = generate(scene);
  const std::string svg = renderSvg(g.view);
  EXPECT_NE(svg.find("id=\"block_grasp-a&amp;b-c\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("id=\"block_grasp-c-a&amp;b\""), std::string::npos);
  EXPECT_EQ(svg.find("a&b"), std::string::npos) << "raw & in the SVG";
  TopViewOptions options;
  options.id_prefix = "it3-";
  const std::string prefixed = renderSvg(g.view, options);
  EXPECT_NE(prefixed.find("id=\"it3-object-c\""), std::string::npos);
  EXPECT_EQ(prefixed.find("id=\"object-c\""), std::string::npos);
}

TEST(TopView, PngIsTheSameDrawing) {
  const Generated g = generate(defaultScene());
  const std::string svg = renderSvg(g.view);
  const std::vector<std::uint8_t> png = renderPng(g.view);
  const auto [w, h] = pngSize(png);
  EXPECT_EQ(w, svgAttr(svg, "width"));
  EXPECT_EQ(h, svgAttr(svg, "height"));
  EXPECT_GT(w, 300);
  EXPECT_LT(png.size(), 300u * 1024u);
}

TEST(TopView, EmptyStateStillDraws) {
  StateView v;
  v.table_outline = {{0.15, -0.5}, {1.35, -0.5}, {1.35, 0.5}, {0.15, 0.5}};
  planView(v);
  const std::string svg = renderSvg(v);
  EXPECT_EQ(count(svg, "class=\"object\""), 0u);
  EXPECT_NE(svg.find("nothing to do"), std::string::npos);
  EXPECT_GT(pngSize(renderPng(v)).first, 0);
}

nlohmann::json stateDocument(const Generated& g) {
  // The fields of tableclear-state/1 that the view reads (geometry/state_json.hpp).
  nlohmann::json doc;
  doc["format"] = "tableclear-state/1";
  doc["scene"] = "default7";
  const auto& s = g.result.state;
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  for (std::size_t i = 0; i < g.seen.models.size(); ++i) {
    const auto& m = g.seen.models[i];
    const auto& o = g.result.objects[i];
    doc["objects"].push_back({{"name", m.name},
                              {"graspable", o.grasp.fits},
                              {"centroid", vec(m.centroid)},
                              {"top_centroid", vec(m.top_centroid)},
                              {"axis1", vec(m.axis1)},
                              {"axis2", vec(m.axis2)},
                              {"size", vec(m.box.size)},
                              {"grasp_position", vec(o.grasp.pose.translation())}});
    for (int d = 0; d < 4; ++d) {
      const auto& p = o.pushes[static_cast<std::size_t>(d)];
      doc["pushes"].push_back({{"object", m.name},
                               {"dir", symbolic::directionName(d)},
                               {"direction", vec(p.direction)},
                               {"length_m", p.length_m},
                               {"cost", p.cost},
                               {"feasible", p.feasible()}});
    }
  }
  auto name = [&](int i) { return s.objects[static_cast<std::size_t>(i)].name; };
  doc["facts"]["on"] = nlohmann::json::array();
  doc["facts"]["block_grasp"] = nlohmann::json::array();
  doc["facts"]["block_push"] = nlohmann::json::array();
  for (const auto& f : s.on) doc["facts"]["on"].push_back({name(f.top), name(f.bottom)});
  for (const auto& f : s.block_grasp)
    doc["facts"]["block_grasp"].push_back({name(f.blocker), name(f.blocked)});
  for (const auto& f : s.block_push) {
    doc["facts"]["block_push"].push_back(
        {name(f.blocker), name(f.pushed), symbolic::directionName(f.dir)});
  }
  return doc;
}

TEST(Documents, StateDocumentGivesTheSameFactsAndPlan) {
  const Generated g = generate(defaultScene());
  StateView v = stateViewFromJson(stateDocument(g).dump(), "s.json");
  EXPECT_EQ(v.state, g.result.state);
  ASSERT_EQ(v.objects.size(), 7u);
  for (const auto& o : v.objects) EXPECT_EQ(o.outline.size(), 4u) << "oriented box";
  planView(v);
  EXPECT_EQ(v.plan, g.view.plan);
  const std::string svg = renderSvg(v);
  EXPECT_EQ(count(svg, "class=\"relation block_push\""), g.result.state.block_push.size());

  const std::string plan_doc =
      std::string(R"J({"format":"tableclear-plan/1","status":"solved","cost":2,"plan":[")J") +
      symbolic::toString(g.view.plan.front(), v.state) + "\"]}";
  const PlanDocument p = planFromJson(plan_doc, "p.json", v.state);
  ASSERT_EQ(p.plan.size(), 1u);
  EXPECT_EQ(p.plan.front(), g.view.plan.front());
}

TEST(Documents, BadDocumentsSayWhatIsWrong) {
  auto code = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return static_cast<int>(e.code());
    }
    return 0;
  };
  EXPECT_EQ(code([] { documentFormat("{not json", "x.json"); }), 32);
  EXPECT_EQ(code([] { documentFormat("{\"a\":1}", "x.json"); }), 33);
  EXPECT_EQ(code([] { stateViewFromJson("{\"format\":\"tableclear-state/1\"}", "x.json"); }), 33);
  EXPECT_EQ(code([] {
              stateViewFromJson(
                  R"J({"format":"tableclear-state/1","objects":[{"name":"a","centroid":[0,0],
                                "axis1":[1,0,0],"axis2":[0,1,0],"size":[0.1,0.1,0.1]}]})J",
                  "x.json");
            }),
            33);
  const Generated g = generate(defaultScene());
  EXPECT_EQ(code([&] {
              planFromJson(R"J({"format":"tableclear-plan/1","plan":["(grasp nobody)"]})J",
                           "p.json", g.result.state);
            }),
            33);
  EXPECT_EQ(code([&] {
              planFromJson(R"J({"format":"tableclear-plan/1","plan":["(push )" ]})J", "p.json",
                           g.result.state);
            }),
            33);
  try {
    planFromJson(R"J({"format":"tableclear-plan/1","plan":["(grasp nobody)"]})J", "p.json",
                 g.result.state);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: plan[0]"), std::string::npos) << e.what();
  }
}

// A short real run in MuJoCo (ground-truth perception keeps it quick): the report has one
// section per iteration, the camera image before each, and the summary's numbers.
TEST(RunReport, SectionsImagesAndSummaryOfARealRun) {
  const Scene scene = test::sceneOf({test::box("a", 0.5, 0.12, {0.05, 0.06, 0.06}),
                                     test::box("b", 0.62, -0.1, {0.05, 0.05, 0.05}, 0.3)},
                                    "two");
  pipeline::SimEnvironment env(scene, sim::SimOptions{}, DepthNoiseOptions{});
  RunReport report(scene);
  pipeline::StandardLoopOptions options;
  options.perception_source = pipeline::PerceptionSource::kGroundTruth;
  options.max_iterations = 6;
  options.on_iteration = [&](const pipeline::IterationRecord& r) {
    report.addIteration(r);
    report.addCameraImage(const_cast<sim::World&>(env.world()).renderRgb());
  };
  report.addCameraImage(const_cast<sim::World&>(env.world()).renderRgb());
  const auto robot = kinematics::RobotModel::barrettWam(
      poseFromXyzRpy(scene.robot.base_xyz, scene.robot.base_rpy));
  const pipeline::RunResult run = pipeline::runLoop(env, robot, options);
  report.setResult(run, pipeline::RunInfo{scene.name, 2, "planner", "ground_truth", 1});
  ASSERT_TRUE(run.cleared);
  const std::string html = report.html();
  const auto n = static_cast<std::size_t>(run.iterations);
  ASSERT_EQ(report.iterations().size(), run.records.size());
  EXPECT_EQ(count(html, "class=\"iteration\""), run.records.size());
  for (std::size_t k = 1; k <= run.records.size(); ++k) {
    EXPECT_EQ(count(html, "id=\"iteration-" + std::to_string(k) + "\""), 1u);
    EXPECT_EQ(count(html, "id=\"camera-" + std::to_string(k) + "\""), 1u);
    EXPECT_EQ(count(html, "id=\"segmentation-" + std::to_string(k) + "\""), 1u);
  }
  // Camera images: one per iteration, the start (shared with iteration 1) and the end.
  EXPECT_EQ(count(html, "src=\"data:image/jpeg;base64,"), run.records.size() + 2);
  EXPECT_EQ(count(html, "src=\"data:image/png;base64,"), run.records.size());
  // One inline state view per iteration (its ids prefixed), and the time chart.
  EXPECT_EQ(count(html, "<svg"), run.records.size() + 1);
  EXPECT_EQ(count(html, "id=\"it1-object-a\""), 1u);
  EXPECT_EQ(count(html, "class=\"bar\""), run.records.size());
  EXPECT_NE(html.find("<td data-key=\"actions\">" + std::to_string(run.actions) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"iterations\">" + std::to_string(n) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"cleared\">yes</td>"), std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"objects_removed\">2</td>"), std::string::npos);
  // Self-contained: nothing to fetch.
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("src=\"file"), std::string::npos);
  // The executed actions are listed against the initial plan.
  for (const auto& r : run.records) {
    if (r.action) {
      EXPECT_NE(html.find(r.action_text), std::string::npos) << r.action_text;
    }
  }
}

TEST(RunReport, EncodesAndShrinksImages) {
  sim::RgbImage img;
  img.width = 64;
  img.height = 32;
  img.rgb.assign(64 * 32 * 3, 200);
  const auto png = encodeRgb(img, 32, false);
  EXPECT_EQ(pngSize(png), std::make_pair(32, 16));
  EXPECT_EQ(dataUri("image/png", {'M', 'a', 'n'}), "data:image/png;base64,TWFu");
  EXPECT_EQ(dataUri("x", {'M', 'a'}), "data:x;base64,TWE=");
  img.rgb.pop_back();
  EXPECT_THROW(encodeRgb(img, 32), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::report
