// State generation on hand-built scenes whose facts were worked out by hand (see comments).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "scene_builder.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::geometry {
namespace {

using test::box;
using test::sceneOf;
using Facts2 = std::set<std::pair<std::string, std::string>>;
using Facts3 = std::set<std::tuple<std::string, std::string, std::string>>;

struct Generated {
  PerfectPerceptionResult seen;
  StateResult r;
  int index(const std::string& name) const {
    for (int i = 0; i < r.state.numObjects(); ++i) {
      if (r.state.objects[static_cast<size_t>(i)].name == name) return i;
    }
    ADD_FAILURE() << "no object " << name;
    return 0;
  }
  const ObjectState& object(const std::string& name) const {
    return r.objects[static_cast<size_t>(index(name))];
  }
  std::string name(int i) const { return r.state.objects[static_cast<size_t>(i)].name; }
  Facts2 on() const {
    Facts2 f;
    for (const auto& x : r.state.on) f.insert({name(x.top), name(x.bottom)});
    return f;
  }
  Facts2 blockGrasp() const {
    Facts2 f;
    for (const auto& x : r.state.block_grasp) f.insert({name(x.blocker), name(x.blocked)});
    return f;
  }
  Facts3 blockPush() const {
    Facts3 f;
    for (const auto& x : r.state.block_push) {
      f.insert({name(x.blocker), name(x.pushed), symbolic::directionName(x.dir)});
    }
    return f;
  }
};

Generated generate(const Scene& scene, const StateOptions& options = {}) {
  Generated g;
  g.seen = perceiveGroundTruth(scene);
  g.r = generateState(g.seen.models, g.seen.table, options);
  return g;
}

TEST(StateGenerator, IsolatedObjectIsGraspableAndInNoFact) {
  const auto g = generate(sceneOf({box("alone", 0.6, 0.0, {0.05, 0.12, 0.05}, 0.3)}));
  ASSERT_EQ(g.r.state.numObjects(), 1);
  EXPECT_TRUE(g.object("alone").grasp.fits);
  EXPECT_TRUE(g.r.state.objects[0].grasp_feasible);
  EXPECT_TRUE(g.r.state.on.empty());
  EXPECT_TRUE(g.r.state.block_grasp.empty());
  EXPECT_TRUE(g.r.state.block_push.empty());
  // Already graspable: a push would move it 0 m, and a push that moves nothing is not an action
  // (issue 32; the planner used such pushes for their symbolic effect alone).
  for (const auto& p : g.object("alone").pushes) {
    EXPECT_FALSE(p.feasible());
    EXPECT_EQ(p.status, PushStatus::kNoDisplacement);
    EXPECT_EQ(p.length_m, 0.0);
  }
  for (bool feasible : g.r.state.objects[0].push_feasible) EXPECT_FALSE(feasible);
}

TEST(StateGenerator, BoxOnAnotherIsOnAndNotTheReverse) {
  const auto g = generate(sceneOf({box("bottom", 0.6, 0.0, {0.12, 0.16, 0.04}),
                                   box("top", 0.6, 0.01, {0.05, 0.07, 0.04}, 0.4, 0.04)}));
  ASSERT_EQ(g.r.state.numObjects(), 2);
  EXPECT_EQ(g.on(), (Facts2{{"top", "bottom"}}));
  // The support does not block the grasp of what stands on it (rule in the header).
  EXPECT_EQ(g.blockGrasp().count({"bottom", "top"}), 0u);
}

TEST(StateGenerator, HiddenObjectUnderAWiderOneIsUnseen) {
  const auto g = generate(sceneOf({box("small", 0.6, 0.0, {0.03, 0.03, 0.03}),
                                   box("lid", 0.6, 0.0, {0.10, 0.10, 0.01}, 0.0, 0.03)}));
  EXPECT_EQ(g.seen.models.size(), 1u);
  ASSERT_EQ(g.seen.unseen.size(), 1u);
  EXPECT_NE(g.seen.unseen[0].find("small"), std::string::npos);
}

TEST(StateGenerator, BoxesOneCentimetreApartBlockEachOthersGrasp) {
  // Long axes along x, side by side along y with a 1 cm gap: the open fingers (7 cm apart
  // across y) reach into the neighbour.
  const auto g = generate(
      sceneOf({box("a", 0.6, 0.0, {0.12, 0.05, 0.05}), box("b", 0.6, 0.06, {0.12, 0.05, 0.05})}));
  EXPECT_EQ(g.blockGrasp(), (Facts2{{"a", "b"}, {"b", "a"}}));
  EXPECT_TRUE(g.on().empty());
}

TEST(StateGenerator, TurnedGraspAvoidsTheNeighboursBesideAShortBox) {
  // Two 6 x 4.5 cm boxes side by side along y with a 3 cm gap: grasped across, the open fingers
  // (7 cm apart, 3 cm thick, along y) reach into the neighbour and each blocks the other. Both
  // fit the gripper along x too (6 cm < 7 cm opening): turned a quarter, the fingers close along
  // x and the gripper is only its 6 cm depth wide along y, leaving 2.25 cm to the neighbour.
  const Scene scene =
      sceneOf({box("a", 0.6, 0.0, {0.06, 0.045, 0.05}), box("b", 0.6, 0.075, {0.06, 0.045, 0.05})});
  const auto across = generate(scene);
  EXPECT_EQ(across.blockGrasp(), (Facts2{{"a", "b"}, {"b", "a"}}));
  EXPECT_FALSE(across.object("a").grasp.turned);
  StateOptions turned_options;
  turned_options.turned_grasps = true;
  const auto turned = generate(scene, turned_options);
  EXPECT_TRUE(turned.blockGrasp().empty());
  for (const char* name : {"a", "b"}) {
    const GraspInfo& g = turned.object(name).grasp;
    EXPECT_TRUE(g.turned) << name;
    EXPECT_TRUE(g.fits) << name;
    EXPECT_NEAR(g.width_m, 0.06, 0.003) << name;  // the box's length, now across the fingers
    // Fingers close along the principal axis (x here), still approaching down the normal.
    EXPECT_NEAR(std::abs(g.pose.linear().col(1).dot(Eigen::Vector3d::UnitX())), 1.0, 1e-6) << name;
    EXPECT_NEAR(g.pose.linear().col(2).z(), -1.0, 1e-9) << name;
  }
  // A long box cannot be turned: 12 cm does not fit the opening, the blocked grasp stays.
  const auto long_boxes = generate(
      sceneOf({box("a", 0.6, 0.0, {0.12, 0.05, 0.05}), box("b", 0.6, 0.06, {0.12, 0.05, 0.05})}),
      turned_options);
  EXPECT_EQ(long_boxes.blockGrasp(), (Facts2{{"a", "b"}, {"b", "a"}}));
  EXPECT_FALSE(long_boxes.object("a").grasp.turned);
}

// Issue 32: a block too narrow across its principal axis for the closed gripper (2.1 cm < 3 cm
// closing minus the width tolerance) that fits along it (4.8 cm < 7 cm opening) is grasped
// turned, across its wide side — not "does not fit".
TEST(StateGenerator, ANarrowBlockIsGraspedAcrossItsWideSide) {
  const Scene scene = sceneOf({box("block", 0.6, 0.0, {0.048, 0.021, 0.06})});
  StateOptions options;
  options.width_tolerance_m = 0.008;  // the loop's (LoopOptions::grasp_width_tolerance_m)
  const auto plain = generate(scene, options);
  EXPECT_FALSE(plain.object("block").grasp.fits) << "without turned grasps: 2.1 cm is too narrow";
  EXPECT_FALSE(plain.r.state.objects[static_cast<size_t>(plain.index("block"))].grasp_feasible);
  options.turned_grasps = true;
  const auto turned = generate(scene, options);
  const GraspInfo& g = turned.object("block").grasp;
  EXPECT_TRUE(g.fits);
  EXPECT_TRUE(g.turned);
  EXPECT_NEAR(g.width_m, 0.048, 0.004);
  EXPECT_NEAR(std::abs(g.pose.linear().col(1).dot(Eigen::Vector3d::UnitX())), 1.0, 1e-6);
  EXPECT_TRUE(turned.r.state.objects[static_cast<size_t>(turned.index("block"))].grasp_feasible);
  // One that fits neither way (2.1 × 1.5 cm) stays infeasible.
  const auto thin = generate(sceneOf({box("pin", 0.6, 0.0, {0.021, 0.015, 0.06})}), options);
  EXPECT_FALSE(thin.object("pin").grasp.fits);
  EXPECT_FALSE(thin.object("pin").grasp.turned);
}

// Issue 32, grasp candidates: a 4 × 4 cm block with a 2 cm post 5 mm beyond each open finger,
// either way it can be grasped across a principal axis. Both principal grasps are blocked at
// the loop's 1 cm clearance; the grasp turned 45° passes between the posts (its fingers'
// corners stay 1.5 cm from them), so no block_grasp fact holds.
TEST(StateGenerator, AGraspTurnedBetweenTheNeighboursIsChosen) {
  const double c = 0.085;  // post centres: finger outer face (6.5 cm) + 5 mm + 1.5 cm
  const Scene scene =
      sceneOf({box("block", 0.6, 0.0, {0.04, 0.04, 0.06}), box("n", 0.6, c, {0.02, 0.03, 0.04}),
               box("s", 0.6, -c, {0.02, 0.03, 0.04}), box("e", 0.6 + c, 0.0, {0.03, 0.02, 0.04}),
               box("w", 0.6 - c, 0.0, {0.03, 0.02, 0.04})});
  StateOptions options;
  options.grasp_clearance_m = 0.01;
  options.turned_grasps = true;
  const auto principal = generate(scene, options);
  EXPECT_EQ(principal.blockGrasp().size(), 2u) << "the quarter turn is blocked too";
  EXPECT_EQ(principal.object("block").grasp.candidates, 2);
  options.grasp_yaw_step_deg = 15.0;
  const auto turned = generate(scene, options);
  for (const auto& [blocker, blocked] : turned.blockGrasp()) EXPECT_NE(blocked, "block");
  const GraspInfo& g = turned.object("block").grasp;
  EXPECT_NEAR(std::abs(g.yaw_deg), 45.0, 1e-9);
  EXPECT_TRUE(g.fits);
  EXPECT_GE(g.clearance_m, 0.01);
  EXPECT_EQ(g.candidates, 12) << "every 15°: all fit a 4 cm square (5.7 cm across at 45°)";
  // Its width is the square's across the closing axis, which lies on the table.
  const Eigen::Vector3d closing = g.pose.linear().col(1);
  EXPECT_NEAR(closing.z(), 0.0, 1e-9);
  EXPECT_GT(g.width_m, 0.05) << "between the box's axes, not along one";
  EXPECT_LE(g.width_m, options.gripper.opening_m - options.grasp_yaw_width_margin_m);
}

// Issue 32, depth candidates: an 8 cm tall block with a 3 cm tall neighbour beside it, under
// one finger. At the standard depth the finger comes down to 3.5 cm above the table, beside the
// neighbour's top; 1 cm higher it passes 7.5 mm above it.
TEST(StateGenerator, AShallowerGraspPassesAboveALowNeighbour) {
  const Scene scene = sceneOf(
      {box("tall", 0.6, 0.0, {0.08, 0.05, 0.08}), box("low", 0.6, 0.05, {0.08, 0.03, 0.03})});
  StateOptions options;
  options.grasp_clearance_m = 0.0075;
  options.turned_grasps = true;
  options.grasp_yaw_step_deg = 15.0;
  const auto standard = generate(scene, options);
  ASSERT_EQ(standard.blockGrasp().count({"low", "tall"}), 1u) << "the finger meets the low box";
  EXPECT_DOUBLE_EQ(standard.object("tall").grasp.raise_m, 0.0);
  options.grasp_raise_step_m = 0.01;
  const auto raised = generate(scene, options);
  EXPECT_EQ(raised.blockGrasp().count({"low", "tall"}), 0u);
  const GraspInfo& g = raised.object("tall").grasp;
  EXPECT_NEAR(g.raise_m, 0.01, 1e-9) << "the least raise that is free";
  EXPECT_NEAR(g.pose.translation().z(), standard.object("tall").grasp.pose.translation().z() + 0.01,
              1e-9);
  EXPECT_TRUE(g.fits);
  EXPECT_GE(g.clearance_m, options.grasp_clearance_m);
  // The fingers still cover 2.5 cm of the block or more: 8 cm − 3.5 cm − 1 cm.
  EXPECT_GE(0.08 - (g.pose.translation().z() - 0.5 * options.gripper.finger_height_m),
            options.grasp_min_finger_overlap_m);
  // The 3 cm box has no shallower candidate: its fingers cover only its 2.5 cm above the
  // support clearance already.
  EXPECT_DOUBLE_EQ(raised.object("low").grasp.raise_m, 0.0);
}

// Issue 32, pushes low: a 6 cm box is pushed with the fingers' closing point at half its
// height or lower (as low as the table allows), upright; a 25 cm box, whose wrist would hit it
// that low, with the gripper leaning back, its fingers' lower front edge just above the table
// and pushing_offset_m behind the box, the whole gripper behind the box's back face.
TEST(StateGenerator, PushesAreLowAndTallObjectsArePushedLeaningBack) {
  StateOptions options;
  options.low_pushes = true;
  const auto low = generate(
      sceneOf({box("low", 0.6, 0.0, {0.05, 0.12, 0.06}), box("n", 0.65, 0.0, {0.04, 0.12, 0.06})}),
      options);
  bool any_low = false;
  for (const auto& p : low.object("low").pushes) {
    if (!p.feasible()) continue;
    any_low = true;
    EXPECT_LE(p.pushing_pose.translation().z(), 0.03 + 1e-9);
    EXPECT_NEAR(p.pushing_pose.linear().col(2).z(), -1.0, 1e-9) << "upright";
  }
  EXPECT_TRUE(any_low);
  const auto tall = generate(sceneOf({box("tall", 0.6, 0.0, {0.05, 0.06, 0.25}),
                                      box("n", 0.6, 0.075, {0.12, 0.08, 0.25})}),
                             options);
  const TriangleMesh closed = gripperMesh(options.gripper, false);
  const ObjectModel& model = tall.seen.models[static_cast<size_t>(tall.index("tall"))];
  bool any_tall = false;
  for (const auto& p : tall.object("tall").pushes) {
    if (!p.feasible()) continue;
    any_tall = true;
    const Eigen::Vector3d approach = p.pushing_pose.linear().col(2);
    EXPECT_NEAR(std::acos(-approach.z()) * 180.0 / M_PI, options.push_tilt_deg, 1e-6);
    EXPECT_GT(approach.dot(p.direction), 0.0) << "fingertips forward, wrist back";
    double lowest = 1.0, front = -1.0, back = 1.0;
    for (const auto& v : closed.vertices) {
      const Eigen::Vector3d w = p.pushing_pose * v;
      lowest = std::min(lowest, w.z());
      front = std::max(front, w.dot(p.direction));
    }
    for (const auto& v : model.hull.vertices) back = std::min(back, v.dot(p.direction));
    EXPECT_NEAR(lowest, options.push_table_clearance_m, 1e-6);
    EXPECT_NEAR(front, back - options.pushing_offset_m, 1e-6) << "the gripper is behind the box";
  }
  EXPECT_TRUE(any_tall);
  options.low_pushes = false;  // docs/design.md: 2.25 cm below the top, upright
  const auto high = generate(sceneOf({box("tall", 0.6, 0.0, {0.05, 0.06, 0.25}),
                                      box("n", 0.6, 0.075, {0.12, 0.08, 0.25})}),
                             options);
  for (const auto& p : high.object("tall").pushes) {
    if (p.feasible()) {
      EXPECT_NEAR(p.pushing_pose.translation().z(), 0.25 - 0.0225, 1e-6);
    }
  }
}

// Issue 32, the lift: a box beside a taller one is lifted until its bottom clears the taller
// one's top by lift_clearance_m, and so is the taller one beside the lower; an object farther
// than lift_neighbour_m is not a neighbour (min_lift_m), and no lift exceeds lift_height_m.
TEST(StateGenerator, TheLiftClearsTheTallestNeighbour) {
  const auto g = generate(
      sceneOf({box("a", 0.5, 0.0, {0.05, 0.05, 0.06}), box("b", 0.5, 0.1, {0.05, 0.05, 0.2}),
               box("far", 0.9, -0.3, {0.05, 0.05, 0.28})}));
  const GraspInfo& a = g.object("a").grasp;
  EXPECT_NEAR(a.rise_to_clear_m, 0.2, 1e-6) << "b's top; 'far' is the carry's to avoid";
  EXPECT_NEAR(g.object("b").grasp.rise_to_clear_m, 0.06, 1e-6) << "a is 6 cm tall";
  EXPECT_NEAR(g.object("far").grasp.rise_to_clear_m, 0.0, 1e-9) << "no neighbour";
  const WaypointOptions w;
  const TablePlane& table = g.seen.table;
  const auto lift = [&](const GraspInfo& grasp) {
    const auto waypoints = graspWaypoints(grasp, table, w);
    return table.signedDistance(waypoints[2].pose.translation()) -
           table.signedDistance(grasp.pose.translation());
  };
  EXPECT_NEAR(lift(a), 0.2 + w.lift_clearance_m, 1e-6);
  EXPECT_NEAR(lift(g.object("b").grasp), 0.06 + w.lift_clearance_m, 1e-6);
  EXPECT_NEAR(lift(g.object("far").grasp), w.min_lift_m, 1e-6);
  GraspInfo beside_a_tower = a;
  beside_a_tower.rise_to_clear_m = 1.0;
  EXPECT_NEAR(lift(beside_a_tower), w.lift_height_m, 1e-6);
}

TEST(StateGenerator, BoxesFarApartDoNotBlock) {
  // 20 cm gap: beyond the pushing pose (5 cm offset + 6 cm gripper depth) and the grasp margin.
  const auto g = generate(
      sceneOf({box("a", 0.6, 0.0, {0.12, 0.05, 0.05}), box("b", 0.6, 0.25, {0.12, 0.05, 0.05})}));
  EXPECT_TRUE(g.blockGrasp().empty());
  EXPECT_TRUE(g.blockPush().empty());
}

TEST(StateGenerator, BoxWiderThanTheOpeningIsNotGraspableAndCannotBePushed) {
  const auto g = generate(sceneOf({box("wide", 0.6, 0.0, {0.09, 0.12, 0.05})}));
  const auto& o = g.object("wide");
  EXPECT_FALSE(o.grasp.fits);
  EXPECT_GT(o.grasp.width_m, GripperParams{}.opening_m);
  EXPECT_FALSE(g.r.state.objects[0].grasp_feasible);
  for (int d = 0; d < 4; ++d) {
    EXPECT_EQ(o.pushes[static_cast<size_t>(d)].status, PushStatus::kGripperDoesNotFit);
    EXPECT_FALSE(g.r.state.objects[0].push_feasible[static_cast<size_t>(d)]);
  }
}

TEST(StateGenerator, ThinBoxNarrowerThanTheClosedGripperIsNotGraspable) {
  const auto g = generate(sceneOf({box("thin", 0.6, 0.0, {0.15, 0.02, 0.05})}));
  EXPECT_FALSE(g.object("thin").grasp.fits);
}

/// Thesis Fig. 4.32: o0 and o1 side by side (long axes along x, 1 cm apart), o2 across their
/// +x ends (long axis along y), 1 cm away. Worked out by hand with the default options:
///  o0 dir1 (+x) runs into o2; dir2 (−x) is free but the pushing pose (at +x) hits o2;
///  dir3 (+y) runs into o1; dir4 (−y) has its pushing pose inside o1. o1 likewise. o2's
///  dir3 (−x) runs into o0 and o1, its dir4 pushing pose (at −x) hits both; along its long
///  axis (dir1, dir2) it is free. These are exactly the thesis's twelve block_push facts.
TEST(StateGenerator, ThesisFigure432Facts) {
  const auto g = generate(
      sceneOf({box("o0", 0.55, 0.0, {0.15, 0.05, 0.05}), box("o1", 0.55, 0.06, {0.15, 0.05, 0.05}),
               box("o2", 0.66, 0.03, {0.05, 0.15, 0.05})}));
  ASSERT_EQ(g.r.state.numObjects(), 3);
  EXPECT_TRUE(g.on().empty());
  EXPECT_EQ(g.blockGrasp(), (Facts2{{"o1", "o0"}, {"o0", "o1"}, {"o0", "o2"}, {"o1", "o2"}}));
  EXPECT_EQ(g.blockPush(), (Facts3{{"o2", "o0", "dir1"},
                                   {"o2", "o0", "dir2"},
                                   {"o1", "o0", "dir3"},
                                   {"o1", "o0", "dir4"},
                                   {"o2", "o1", "dir1"},
                                   {"o2", "o1", "dir2"},
                                   {"o0", "o1", "dir3"},
                                   {"o0", "o1", "dir4"},
                                   {"o0", "o2", "dir3"},
                                   {"o1", "o2", "dir3"},
                                   {"o0", "o2", "dir4"},
                                   {"o1", "o2", "dir4"}}));
  // Push lengths (multiples of 3 cm) from the same hand computation.
  const auto& o0 = g.object("o0").pushes;
  EXPECT_NEAR(o0[0].length_m, 0.15, 1e-9);  // gripper 2 cm past o1's end
  EXPECT_NEAR(o0[1].length_m, 0.15, 1e-9);
  EXPECT_NEAR(o0[2].length_m, 0.03, 1e-9);  // o1 ignored once it blocks
  EXPECT_NEAR(o0[3].length_m, 0.06, 1e-9);  // fingers 2 cm clear of o1
  const auto& o2 = g.object("o2").pushes;
  EXPECT_NEAR(o2[0].length_m, 0.12, 1e-9);
  EXPECT_NEAR(o2[1].length_m, 0.12, 1e-9);
  EXPECT_NEAR(o2[3].length_m, 0.06, 1e-9);
  // Directions follow the sign rule: o2's axis1 is +y, so dir3 = axis2 = z × y = −x.
  EXPECT_NEAR(o2[0].direction.y(), 1.0, 1e-6);
  EXPECT_NEAR(o2[2].direction.x(), -1.0, 1e-6);
}

TEST(StateGenerator, PushThatLeavesTheTableIsInfeasible) {
  // Near the +x edge (table ends at x = 1.35), grasp blocked by a neighbour along y; pushing
  // along +x would cross the edge before the gripper is clear.
  const auto g = generate(sceneOf(
      {box("edge", 1.28, 0.0, {0.12, 0.05, 0.05}), box("side", 1.28, 0.06, {0.12, 0.05, 0.05})}));
  const auto& p = g.object("edge").pushes;
  EXPECT_EQ(p[0].status, PushStatus::kLeavesTable);
  EXPECT_FALSE(g.r.state.objects[static_cast<size_t>(g.index("edge"))].push_feasible[0]);
  EXPECT_TRUE(p[1].feasible());  // away from the edge
}

TEST(StateGenerator, PushLongerThanTheLimitIsInfeasible) {
  StateOptions options;
  options.push_max_length_m = 0.09;  // o0 dir1 needs 0.15 in the Fig. 4.32 scene
  const auto g = generate(sceneOf({box("o0", 0.55, 0.0, {0.15, 0.05, 0.05}),
                                   box("o1", 0.55, 0.06, {0.15, 0.05, 0.05})}),
                          options);
  EXPECT_EQ(g.object("o0").pushes[0].status, PushStatus::kTooLong);
  EXPECT_TRUE(g.object("o0").pushes[2].feasible());
}

TEST(StateGenerator, PushThatLeavesTheCameraViewIsInfeasible) {
  // The pair of PushLongerThanTheLimitIsInfeasible: o0 dir1 (+x) needs 0.15 m, which carries
  // its far end from x = 0.625 to 0.775, out of a view that ends at x = 0.7.
  StateOptions options;
  options.in_view = [](const Eigen::Vector3d& p) { return p.x() < 0.7; };
  const Scene scene = sceneOf(
      {box("o0", 0.55, 0.0, {0.15, 0.05, 0.05}), box("o1", 0.55, 0.06, {0.15, 0.05, 0.05})});
  const auto g = generate(scene, options);
  EXPECT_EQ(g.object("o0").pushes[0].status, PushStatus::kLeavesView);
  EXPECT_FALSE(g.r.state.objects[static_cast<size_t>(g.index("o0"))].push_feasible[0]);
  EXPECT_TRUE(g.object("o0").pushes[2].feasible());                // −x: stays in view
  EXPECT_TRUE(generate(scene).object("o0").pushes[0].feasible());  // no view given: no constraint
  EXPECT_STREQ(pushStatusName(PushStatus::kLeavesView), "leaves_view");
}

TEST(StateGenerator, ObjectsOutsideTheViewOrWorkspaceMayBePushedBackOnly) {
  // The pair above, seen by a view that ends at x = 0.6: o0's far end (x = 0.625) is already out.
  // Pushing it further out (+x) loses more of it; pushing it back in (−x) is allowed.
  StateOptions options;
  options.in_view = [](const Eigen::Vector3d& p) { return p.x() < 0.6; };
  const Scene scene = sceneOf(
      {box("o0", 0.55, 0.0, {0.15, 0.05, 0.05}), box("o1", 0.55, 0.06, {0.15, 0.05, 0.05})});
  auto g = generate(scene, options);
  EXPECT_EQ(g.object("o0").pushes[0].status, PushStatus::kLeavesView);
  EXPECT_TRUE(g.object("o0").pushes[1].feasible());
  // Workspace: from the origin, 0.56 to 0.6 m. o0 spans x 0.475–0.625, its centroid at 0.55:
  // already beyond both bounds, so pushes along x (dir1 out, dir2 in) each take it further out.
  options = StateOptions{};
  options.workspace_radius_m = 0.6;
  options.workspace_min_radius_m = 0.56;
  g = generate(scene, options);
  EXPECT_EQ(g.object("o0").pushes[0].status, PushStatus::kLeavesWorkspace);
  EXPECT_EQ(g.object("o0").pushes[1].status, PushStatus::kLeavesWorkspace);
  // Without the inner bound, −x brings its far end back inside: feasible.
  options.workspace_min_radius_m = 0.0;
  g = generate(scene, options);
  EXPECT_EQ(g.object("o0").pushes[0].status, PushStatus::kLeavesWorkspace);
  EXPECT_TRUE(g.object("o0").pushes[1].feasible());
  options.workspace_min_radius_m = 0.7;  // above the outer bound
  EXPECT_THROW(options.validate(), tableclear::InvalidArgument);
}

TEST(StateGenerator, AnObjectBesideTheBaseIsPushedUntilBackInTheWorkspace) {
  // A free box at 0.25 m from the arm's axis, inside the 0.33 m inner bound: graspable as far as
  // its neighbours go (there are none), but out of reach. Its pushes must carry it out to
  // 0.33 m: along +x 0.08 m, i.e. 3 steps of 3 cm; sideways sqrt(0.33² − 0.25²) = 0.215 m,
  // 8 steps; towards the base is infeasible.
  StateOptions options;
  options.workspace_min_radius_m = 0.33;
  const auto g = generate(sceneOf({box("o0", 0.25, 0.0, {0.08, 0.04, 0.05})}), options);
  int checked = 0;
  for (const PushInfo& p : g.object("o0").pushes) {
    SCOPED_TRACE(p.direction.transpose());
    if (p.direction.x() > 0.9) {
      ASSERT_TRUE(p.feasible());
      EXPECT_NEAR(p.length_m, 0.09, 1e-9);
      ++checked;
    } else if (p.direction.x() < -0.9) {
      EXPECT_EQ(p.status, PushStatus::kLeavesWorkspace);
      ++checked;
    } else {
      ASSERT_TRUE(p.feasible());
      EXPECT_NEAR(p.length_m, 0.24, 1e-9);
      ++checked;
    }
    // The pushed approach, where the grasp is planned after the push, lies inside the bound.
    const Eigen::Vector3d end = g.seen.models[0].centroid + p.length_m * p.direction;
    if (p.feasible()) {
      EXPECT_GE(std::hypot(end.x(), end.y()), 0.33);
    }
  }
  EXPECT_EQ(checked, 4);
  // Inside the bound already: nothing to push for.
  options.workspace_min_radius_m = 0.2;
  const auto inside = generate(sceneOf({box("o0", 0.25, 0.0, {0.08, 0.04, 0.05})}), options);
  for (const PushInfo& p : inside.object("o0").pushes) EXPECT_EQ(p.length_m, 0.0);
}

TEST(StateGenerator, PushCostFollowsTheClearanceAtThePushingPose) {
  // "near" sits 3 cm behind the pushing pose of a's dir1 (−x side of a); nothing else around.
  // Pushing pose front face: a's back (x = 0.54) − 5 cm = 0.49; gripper depth 6 cm → its back
  // at 0.43. "near" ends at 0.40: clearance ≈ 3 cm → cost ceil(e^{100·0.02}) = 8.
  // A grasp clearance of 20 cm makes "near" (14 cm from a) block a's grasp, so that a has pushes
  // that move it (a graspable object has none: kNoDisplacement); the cost is the pushing pose's.
  StateOptions options;
  options.grasp_clearance_m = 0.2;
  const auto g = generate(sceneOf({box("a", 0.60, 0.0, {0.12, 0.05, 0.05}),
                                   box("near", 0.37, 0.0, {0.06, 0.05, 0.05})}),
                          options);
  const auto& p = g.object("a").pushes[0];
  ASSERT_TRUE(p.feasible()) << pushStatusName(p.status);
  EXPECT_GT(p.length_m, 0.0);
  EXPECT_NEAR(p.clearance_m, 0.03, 0.005);
  EXPECT_EQ(p.cost, static_cast<int>(std::ceil(std::exp(100 * (0.05 - p.clearance_m)))));
  EXPECT_GE(p.cost, 5);
  EXPECT_LE(p.cost, 13);
  // The other directions have their pushing poses far from "near": cost 1.
  EXPECT_EQ(g.object("a").pushes[1].cost, 1);
}

TEST(StateGenerator, GraspPoseFollowsTheDefinitions) {
  const auto g = generate(sceneOf({box("a", 0.6, 0.1, {0.05, 0.12, 0.06}, 0.0)}));
  const auto& grasp = g.object("a").grasp;
  const auto& model = g.seen.models[0];
  // Approach down the normal; closing across the principal axis (axis1 ≈ ±y here).
  EXPECT_NEAR(grasp.pose.linear().col(2).z(), -1.0, 1e-12);
  EXPECT_NEAR(std::abs(model.axis1.y()), 1.0, 1e-6);
  EXPECT_NEAR(std::abs(grasp.pose.linear().col(1).x()), 1.0, 1e-6);
  EXPECT_NEAR(grasp.pose.translation().z(), model.top_centroid.z() - 0.0225, 1e-12);
  EXPECT_NEAR(grasp.width_m, 0.05, 0.005);
}

TEST(StateGenerator, ALowObjectIsGraspedWithTheFingertipsAboveTheTable) {
  // 3 cm tall: 2.25 cm below its top would put the 4.5 cm fingers' tips 1.5 cm into the table.
  // The closing point rises to half a finger + support_clearance_m (5 mm) above it: 2.75 cm.
  const auto low = generate(sceneOf({box("low", 0.6, 0.0, {0.05, 0.10, 0.03})}));
  const StateOptions defaults;
  const double tips =
      low.object("low").grasp.pose.translation().z() - 0.5 * defaults.gripper.finger_height_m;
  EXPECT_NEAR(tips, defaults.support_clearance_m, 1e-3);
  // 6 cm tall: docs/design.md's 2.25 cm below the top already keeps them 1.5 cm above.
  const auto tall = generate(sceneOf({box("tall", 0.6, 0.0, {0.05, 0.10, 0.06})}));
  EXPECT_NEAR(tall.object("tall").grasp.pose.translation().z(), 0.06 - defaults.grasp_depth_m,
              1e-3);
}

TEST(StateGenerator, DeterministicForTheSameInput) {
  const Scene scene = defaultScene();
  const auto a = generate(scene);
  const auto b = generate(scene);
  EXPECT_EQ(a.r.state, b.r.state);
  EXPECT_EQ(a.blockPush(), b.blockPush());
}

TEST(StateGenerator, ThesisScenesGiveFacts) {
  const std::filesystem::path dir = std::filesystem::path(TABLECLEAR_DATA_DIR) / "scenes/thesis";
  int scenes = 0;
  for (const char* file :
       {"simple3_1.json", "simple4_1.json", "simple5_1.json", "comparison1.json"}) {
    SCOPED_TRACE(file);
    const Scene scene = readScene((dir / file).string());
    const auto g = generate(scene);
    EXPECT_EQ(g.r.state.numObjects(), static_cast<int>(scene.objects.size()));
    EXPECT_TRUE(g.seen.unseen.empty());
    EXPECT_FALSE(g.r.state.block_push.empty());  // all four are cluttered
    EXPECT_FALSE(g.r.state.block_grasp.empty());
    EXPECT_NO_THROW(g.r.state.validate());
    ++scenes;
  }
  EXPECT_EQ(scenes, 4);
}

TEST(StateGenerator, CylinderOnTheBigBoxInSimple5IsOnIt) {
  const Scene scene = readScene(std::string(TABLECLEAR_DATA_DIR) + "/scenes/thesis/simple5_1.json");
  const auto g = generate(scene);
  EXPECT_EQ(g.on(), (Facts2{{"wood_cylinder_5x2cm", "wood_cube_10cm"}}));
}

TEST(StateGenerator, RejectsBadOptionsAndDuplicateNames) {
  const auto seen = perceiveGroundTruth(sceneOf({box("a", 0.6, 0.0, {0.05, 0.1, 0.05})}));
  StateOptions bad;
  bad.push_step_m = 0;
  EXPECT_THROW(generateState(seen.models, seen.table, bad), tableclear::InvalidArgument);
  auto twice = seen.models;
  twice.push_back(twice[0]);
  EXPECT_THROW(generateState(twice, seen.table), tableclear::InvalidArgument);
}

TEST(StateGenerator, EmptySceneGivesEmptyState) {
  const auto g = generate(sceneOf({}));
  EXPECT_EQ(g.r.state.numObjects(), 0);
}

// The box of issue 17: 6 × 15 × 7 cm, tilted 30°, its lower edge on the table and its bottom
// face on the top edge of a 6 cm tall box. As an oblique sensor sees them: the leaning box's
// top and upper end faces, and the support's whole top, also the part under the overhang
// (seen from the side).
// Each projection then falls inside the other's footprint.
struct Leaning {
  TablePlane table;
  std::vector<ObjectModel> models;
};

Leaning leaningModels() {
  const double tilt = 30.0 * M_PI / 180.0, y0 = -0.08, h = 0.06;
  const double support_edge = y0 + h / std::tan(tilt);
  const SceneObject lean = test::leaningBox("leaning", 0.6, y0, {0.06, 0.15, 0.07}, tilt);
  const Eigen::Vector3d along = lean.pose.linear().col(1), up = lean.pose.linear().col(2);
  std::vector<Eigen::Vector3d> lean_top, support_top;
  for (double s = -0.075; s <= 0.075 + 1e-9; s += 0.005) {
    for (double t = -0.03; t <= 0.03 + 1e-9; t += 0.005) {
      lean_top.push_back(lean.pose.translation() + s * along + 0.035 * up +
                         t * Eigen::Vector3d::UnitX());
    }
  }
  // Its upper end face (facing up the slope, 60° from the vertical) is over the support.
  for (double u = -0.035; u <= 0.035 + 1e-9; u += 0.005) {
    for (double t = -0.03; t <= 0.03 + 1e-9; t += 0.005) {
      lean_top.push_back(lean.pose.translation() + 0.075 * along + u * up +
                         t * Eigen::Vector3d::UnitX());
    }
  }
  for (double y = support_edge; y <= support_edge + 0.06 + 1e-9; y += 0.005) {
    for (double x = 0.57; x <= 0.63 + 1e-9; x += 0.005) support_top.emplace_back(x, y, h);
  }
  Leaning l;
  l.models.push_back(*buildObjectModel("leaning", lean_top, l.table));
  l.models.push_back(*buildObjectModel("support", support_top, l.table));
  return l;
}

TEST(StateGenerator, BoxLeaningOnALowerOneIsOnIt) {
  const Leaning l = leaningModels();
  Generated g;
  g.r = generateState(l.models, l.table);
  EXPECT_EQ(g.on(), (Facts2{{"leaning", "support"}}));
  // Each projection falls inside the other's footprint: the thesis's rule alone says nothing,
  // the height over the overlap decides (6–7.5 cm of the leaning box over the 6 cm top).
  StateOptions thesis_rule_only;
  thesis_rule_only.on_height_margin_m = 1.0;
  g.r = generateState(l.models, l.table, thesis_rule_only);
  EXPECT_TRUE(g.on().empty());
  // The support is neither pushed nor grasped before the leaning box is gone.
  g.r = generateState(l.models, l.table);
  const symbolic::PlanResult p = symbolic::plan(g.r.state);
  ASSERT_EQ(p.status, symbolic::PlanStatus::kSolved);
  const int leaning = g.index("leaning"), support = g.index("support");
  bool leaning_gone = false;
  for (const auto& a : p.plan) {
    if (a.object == support) EXPECT_TRUE(leaning_gone) << symbolic::toString(a, g.r.state);
    if (a.object == leaning && a.kind == symbolic::Action::Kind::kGrasp) leaning_gone = true;
  }
  EXPECT_TRUE(leaning_gone);
  std::string why;
  symbolic::State s = g.r.state;
  EXPECT_FALSE(symbolic::applyAction(s, symbolic::Action::grasp(support), &why));
  for (int d = 0; d < symbolic::kNumDirections; ++d) {
    EXPECT_FALSE(symbolic::applyAction(s, symbolic::Action::push(support, d), &why));
  }
}

TEST(StateGenerator, BoxesSideBySideOfDifferentHeightsStandOnTheTable) {
  // Touching, one taller: their footprints meet along an edge, and neither is on the other.
  const auto g = generate(sceneOf(
      {box("low", 0.6, 0.0, {0.06, 0.06, 0.04}), box("tall", 0.6, 0.06, {0.06, 0.06, 0.12})}));
  EXPECT_TRUE(g.on().empty());
}

// ---------------------------------------------------------------------------------------------
// Ambiguous segments and the singulation push (issue 17). A single 10 × 9 cm box stands in for
// the segment perception makes of two touching 5 × 9 cm boxes (ground truth models each scene
// object on its own).

StateOptions singulating() {
  StateOptions o;
  o.singulation = true;
  return o;
}

const Eigen::Vector3d kSegment(0.10, 0.09, 0.06);

TEST(StateGeneratorSingulation, AWideSegmentIsAmbiguousAndSingulatedAcrossOneEnd) {
  const Scene scene = sceneOf({box("pair", 0.6, 0.0, kSegment)});
  // Off by default (docs/design.md): just too wide.
  EXPECT_FALSE(generate(scene).object("pair").ambiguous);
  EXPECT_FALSE(generate(scene).r.state.objects[0].grasp_feasible);
  const auto g = generate(scene, singulating());
  const ObjectState& o = g.object("pair");
  const symbolic::ObjectInfo& info = g.r.state.objects[0];
  ASSERT_TRUE(o.ambiguous);
  EXPECT_FALSE(o.grasp.fits);
  EXPECT_TRUE(info.ambiguous);
  EXPECT_TRUE(info.grasp_feasible);  // its parts, once singulated
  EXPECT_TRUE(info.singulate_feasible);
  EXPECT_EQ(info.singulate_cost, 1);  // nothing near the gripper
  EXPECT_NO_THROW(g.r.state.validate());
  for (const auto& p : o.pushes) EXPECT_EQ(p.status, PushStatus::kGripperDoesNotFit);
  // axis1 = +x (the 10 cm side), axis2 = +y. First candidate: the +x end, pushed along +y.
  const SingulationInfo& si = o.singulation;
  ASSERT_TRUE(si.feasible());
  EXPECT_EQ(si.end, 1);
  EXPECT_NEAR(si.push.direction.y(), 1.0, 1e-6);
  EXPECT_NEAR(si.push.length_m, 0.09 + 0.04, 1e-6);  // the width across + the margin
  EXPECT_NEAR(si.push.clearance_m, 0.05, 1e-9);
  // The end third: x from 0.6167 to 0.65.
  EXPECT_NEAR(si.part_centroid.x(), 0.6 + 0.05 - 0.1 / 6.0, 2e-3);
  // The gripper covers x 0.6167 … 0.6767 (depth 6 cm across the push), its front finger 5 cm
  // short of the segment's −y side (y = −0.045), fingers in line with the push, the fingers'
  // top 5 mm above the segment's top.
  const Pose& at = si.push.pushing_pose;
  EXPECT_NEAR(at.translation().x(), 0.6 + 0.05 - 0.1 / 3.0 + 0.03, 1e-3);
  EXPECT_NEAR(at.translation().y(), -0.045 - 0.05 - 0.045, 1e-3);
  EXPECT_NEAR(at.translation().z(), 0.06 + 0.005 - 0.0225, 1e-3);
  EXPECT_NEAR(at.linear().col(1).y(), 1.0, 1e-6);   // closing direction along the push
  EXPECT_NEAR(at.linear().col(2).z(), -1.0, 1e-6);  // approach down
  EXPECT_NEAR((si.push.final_pose.translation() - at.translation()).norm(), 0.13 + 0.05, 1e-6);
  // Its waypoints are a push's five.
  const auto w = actionWaypoints(g.r, symbolic::Action::singulate(0), g.seen.table);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[0].name, "pre-push");
  EXPECT_EQ(w[1].name, "pushing");
  EXPECT_EQ(w[3].name, "final");
  EXPECT_EQ(w[4].name, "post-push");
  EXPECT_TRUE(w[1].pose.isApprox(at));
}

TEST(StateGeneratorSingulation, OnlyTooWideSegmentsAreAmbiguous) {
  const auto g = generate(sceneOf({box("fits", 0.5, -0.3, {0.09, 0.06, 0.05}),
                                   box("thin", 0.5, 0.0, {0.15, 0.02, 0.05}),
                                   box("wide", 0.5, 0.3, {0.12, 0.08, 0.05})}),
                          singulating());
  EXPECT_FALSE(g.object("fits").ambiguous);
  EXPECT_FALSE(g.object("thin").ambiguous);  // narrower than the closed gripper: not ambiguous
  EXPECT_TRUE(g.object("wide").ambiguous);
  StateOptions margin = singulating();
  margin.ambiguous_width_margin_m = 0.02;
  EXPECT_FALSE(generate(sceneOf({box("wide", 0.5, 0.3, {0.12, 0.08, 0.05})}), margin)
                   .object("wide")
                   .ambiguous);
}

TEST(StateGeneratorSingulation, ANeighbourBlocksTheSingulationsNearIt) {
  // A box beyond the +x end's +y side: the +x end's part pushed along +y runs into it, and the
  // gripper pushing it along −y stands in it. The −x end pushed along +y is free and clear.
  const auto g = generate(
      sceneOf({box("pair", 0.6, 0.0, kSegment), box("near", 0.65, 0.13, {0.05, 0.05, 0.05})}),
      singulating());
  const SingulationInfo& si = g.object("pair").singulation;
  ASSERT_TRUE(si.feasible());
  EXPECT_EQ(si.end, -1);
  EXPECT_NEAR(si.push.direction.y(), 1.0, 1e-6);
  EXPECT_NEAR(si.push.clearance_m, 0.05, 1e-9);
  EXPECT_STREQ(pushStatusName(PushStatus::kBlocked), "blocked");
}

TEST(StateGeneratorSingulation, ASingulationThatLeavesTheWorkspaceIsInfeasible) {
  StateOptions options = singulating();
  options.workspace_center = Eigen::Vector3d(0.6, 0.0, 0.0);
  options.workspace_radius_m = 0.1;  // every part moved 13 cm ends beyond it
  const auto g = generate(sceneOf({box("pair", 0.6, 0.0, kSegment)}), options);
  const ObjectState& o = g.object("pair");
  ASSERT_TRUE(o.ambiguous);
  EXPECT_EQ(o.singulation.push.status, PushStatus::kLeavesWorkspace);
  EXPECT_FALSE(g.r.state.objects[0].singulate_feasible);
  EXPECT_EQ(g.r.state.objects[0].singulate_cost, 1);
  EXPECT_NO_THROW(g.r.state.validate());
}

TEST(StateGeneratorSingulation, TheLoopMayBarOrDropASingulation) {
  auto g = generate(sceneOf({box("pair", 0.6, 0.0, kSegment), box("x", 0.5, 0.3, kSegment)}),
                    singulating());
  markSingulationInfeasible(g.r, 0, PushStatus::kNotAllowed);
  EXPECT_EQ(g.r.objects[0].singulation.push.status, PushStatus::kNotAllowed);
  EXPECT_TRUE(g.r.state.objects[0].ambiguous);
  EXPECT_FALSE(g.r.state.objects[0].singulate_feasible);
  dropAmbiguity(g.r, 1);
  EXPECT_FALSE(g.r.objects[1].ambiguous);
  EXPECT_EQ(g.r.objects[1].singulation.push.status, PushStatus::kTooManySingulations);
  EXPECT_FALSE(g.r.state.objects[1].ambiguous);
  EXPECT_FALSE(g.r.state.objects[1].grasp_feasible);
  EXPECT_NO_THROW(g.r.state.validate());
  EXPECT_THROW(dropAmbiguity(g.r, 1), tableclear::InvalidArgument);  // no longer ambiguous
  EXPECT_THROW(markSingulationInfeasible(g.r, 0, PushStatus::kFeasible),
               tableclear::InvalidArgument);
  EXPECT_THROW(markSingulationInfeasible(g.r, 5, PushStatus::kBlocked),
               tableclear::InvalidArgument);
  EXPECT_THROW(actionWaypoints(g.r, symbolic::Action::singulate(1), g.seen.table),
               tableclear::InvalidArgument);
  StateOptions bad = singulating();
  bad.singulation_end_fraction = 0.7;
  EXPECT_THROW(bad.validate(), tableclear::InvalidArgument);
}

}  // namespace
}  // namespace tableclear::geometry
