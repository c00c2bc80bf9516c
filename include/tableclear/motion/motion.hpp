#pragma once
/// \file motion.hpp
/// Collision-free joint-space paths for the arm (issue 16, item 3): arm-vs-scene collision
/// checks (FCL narrow phase) and a planner (straight segment first, else OMPL RRT-Connect plus
/// shortcutting). OMPL and FCL stay inside src/motion/*.cpp: this header speaks Eigen and our
/// types.
///
/// What is checked: every collision shape of the arm (RobotModel::linkGeometry(), gripper
/// included) and every object attached to the tool (CollisionWorld::attachToTool) against
/// every obstacle of a CollisionWorld, and attached objects against the arm's links.
/// Arm-vs-arm self collision is NOT checked (the joint limits are relied on); obstacles never
/// collide with each other.
///
/// Metric: joint-space paths are checked at configurations spaced at most `resolution_rad`
/// apart in the Euclidean norm of q (the same rule as OMPL's discrete motion validator).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/pose.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/kinematics/robot_model.hpp"

namespace tableclear::motion {

/// The obstacles the arm must avoid, in the scene frame: convex hulls (the perceived objects'
/// ObjectModel::hull.vertices) and boxes (table slab, bin, camera mount). Copies are cheap
/// (the FCL shapes are shared, immutable).
class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld& other);
  CollisionWorld& operator=(const CollisionWorld& other);
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Adds the convex hull of `vertices` (scene frame). \throws InvalidArgument when the
  /// points span no volume (fewer than 4, coplanar) or `name` is empty.
  void addConvex(const std::string& name, const std::vector<Eigen::Vector3d>& vertices);
  /// Adds a box centred at `pose` (scene frame) with full lengths `size` (m).
  /// \throws InvalidArgument when a size is not positive or `name` is empty.
  void addBox(const std::string& name, const Pose& pose, const Eigen::Vector3d& size);
  /// The table as a slab 0.1 m thick under z = 0 over [x_min, x_max] × [y_min, y_max]: the
  /// default scene's table is x 0.15..1.35, y −0.5..0.5.
  void addTableSlab(double x_min, double x_max, double y_min, double y_max,
                    const std::string& name = "table");

  /// Lets arm link `link` touch obstacle `obstacle` in every later check (the contact an
  /// action makes on purpose: a finger and the object it pushes or grasps). Names need not
  /// exist yet. \throws InvalidArgument for an empty name.
  void allowContact(const std::string& link, const std::string& obstacle);
  /// Attaches the convex hull of `vertices` (in the TCP frame) to the gripper: an object it
  /// carries. From then on every check moves it with the TCP and checks it against every
  /// obstacle and against the arm's own links — all but the tool links that hold it
  /// (LinkGeometry::tool). It is not padded. \throws InvalidArgument as addConvex.
  void attachToTool(const std::string& name, const std::vector<Eigen::Vector3d>& vertices);

  /// Appends every obstacle (and allowed contact) of `other`.
  void add(const CollisionWorld& other);
  /// Removes the obstacle called `name` (e.g. an object the gripper now carries); false when
  /// there is none.
  bool remove(const std::string& name);

  int size() const;
  const std::string& name(int index) const;

  /// True when some arm shape at q overlaps some obstacle; `what`, when given, then names the
  /// first pair found ("<link> vs <obstacle>"). \pre robot.withinLimits(q)
  /// \throws InputError when the robot has links without collision shapes
  ///   (RobotModel::requireCollisionGeometry).
  bool armCollides(const kinematics::RobotModel& robot, const Eigen::VectorXd& q,
                   std::string* what = nullptr) const;

  struct Impl;  ///< FCL shapes (src/motion/collision_world.cpp)
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// True when the straight joint-space segment qa → qb collides (exact arm shapes, no padding;
/// both ends included, checked at most resolution_rad apart); `what` then names the first
/// collision found. \throws InvalidArgument when resolution_rad is not positive.
bool segmentCollides(const kinematics::RobotModel& robot, const CollisionWorld& world,
                     const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double resolution_rad,
                     std::string* what = nullptr);

/// True when some straight segment of `path` (consecutive configurations) collides, checked
/// as segmentCollides does; `what` then names the first collision and `failed_index` (when
/// given) the index of the segment's first configuration.
bool pathCollides(const kinematics::RobotModel& robot, const CollisionWorld& world,
                  const std::vector<Eigen::VectorXd>& path, double resolution_rad,
                  std::string* what = nullptr, int* failed_index = nullptr);

struct PathPlannerOptions {
  /// Largest joint-space step (Euclidean norm of Δq, rad) between checked configurations.
  double resolution_rad = 0.02;
  /// Every arm shape is grown by this much (m) in all of the planner's checks, start and goal
  /// included (so a start closer than this to an obstacle is kStartInCollision). Checks are
  /// discrete: between two checked configurations resolution_rad apart a point of the WAM's
  /// hand moves up to ≈ 1.8 m × resolution_rad (3.6 cm at 0.02 rad), so the unpadded arm can
  /// graze an obstacle between checks by up to half that less the padding. The padding makes
  /// that rare; a strict guarantee needs padding_m ≥ 0.9 m × resolution_rad.
  double padding_m = 0.01;
  /// RRT-Connect's time budget (s); past it the result is kNoPath.
  double time_limit_s = 1.0;
  /// Seeds the planner's sampler and the shortcutting: same seed, same world, same start and
  /// goal → the same path (as long as the plan finishes within time_limit_s).
  std::uint32_t seed = 1;
  /// Random shortcut attempts after the greedy pass (0: greedy pass only).
  int shortcut_attempts = 100;
  /// The caller's termination condition (core/termination.hpp: the loop's step deadline, a
  /// cancel flag), passed to RRT-Connect with time_limit_s (whichever comes first): kStopped.
  /// Default: never.
  Termination stop;
  /// \throws InvalidArgument naming the field when resolution_rad or time_limit_s is not
  ///   positive and finite, padding_m is negative or shortcut_attempts is negative.
  void validate() const;
};

struct PathResult {
  /// kStopped: PathPlannerOptions::stop ended the search (no answer: a path may exist).
  enum class Status { kSolved, kStartInCollision, kGoalInCollision, kNoPath, kStopped };
  Status status = Status::kNoPath;
  /// Joint configurations from start to goal (both included) when kSolved; consecutive ones are
  /// joined by collision-free straight segments (checked at resolution_rad). Empty otherwise.
  std::vector<Eigen::VectorXd> waypoints;
  double planning_ms = 0.0;
  /// Which collision, or why no path ("start in collision: wam_forearm vs box").
  std::string message;
  /// true when the straight segment start → goal was free (no sampling planner ran).
  bool direct = false;
};

const char* pathStatusName(PathResult::Status status);

/// A collision-free joint path start → goal. First the straight segment; if it collides,
/// OMPL RRT-Connect in the box of the joint limits (states valid when armCollides is false,
/// motions checked at resolution_rad), then shortcutting: a greedy pass (from each waypoint,
/// jump to the farthest later one joined by a free segment) and `shortcut_attempts` random
/// shortcuts drawn from a generator seeded with `seed`. OMPL's own PathSimplifier is not used
/// because its random generator cannot be seeded per call; the planner's sampler is ours
/// (seeded per call) and its nearest-neighbour structure is linear, so a plan is
/// deterministic per seed, independent of what was planned before in the process.
/// \throws InvalidArgument when options are invalid or start/goal have the wrong size or
///   lie outside the limits; InputError when the robot has no collision geometry.
PathResult planPath(const kinematics::RobotModel& robot, const CollisionWorld& world,
                    const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                    const PathPlannerOptions& options = {});

}  // namespace tableclear::motion
