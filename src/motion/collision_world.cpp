#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include "arm_checker.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/mesh.hpp"
#include "tableclear/motion/motion.hpp"

namespace tableclear::motion {
namespace {

void requireName(const std::string& name) {
  if (name.empty()) throw InvalidArgument("CollisionWorld: an obstacle needs a name");
}

Eigen::AlignedBox3d boxBounds(const Pose& pose, const Eigen::Vector3d& size) {
  const Eigen::AlignedBox3d local(-0.5 * size, 0.5 * size);
  Eigen::AlignedBox3d out;
  for (int i = 0; i < 8; ++i)
    out.extend(pose * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  return out;
}

std::shared_ptr<const fcl::CollisionGeometryd> armGeometry(const kinematics::CollisionShape& shape,
                                                           double pad) {
  using Type = kinematics::CollisionShape::Type;
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (shape.type) {
    case Type::kSphere:
      g = std::make_shared<fcl::Sphered>(shape.size.x() + pad);
      break;
    case Type::kBox:
      g = std::make_shared<fcl::Boxd>(shape.size + Eigen::Vector3d::Constant(2.0 * pad));
      break;
    case Type::kCylinder:
      g = std::make_shared<fcl::Cylinderd>(shape.size.x() + pad, shape.size.z() + 2.0 * pad);
      break;
  }
  g->computeLocalAABB();
  return g;
}

double boundingRadius(const kinematics::CollisionShape& shape) {
  using Type = kinematics::CollisionShape::Type;
  switch (shape.type) {
    case Type::kSphere:
      return shape.size.x();
    case Type::kBox:
      return 0.5 * shape.size.norm();
    case Type::kCylinder:
      return std::hypot(shape.size.x(), 0.5 * shape.size.z());
  }
  return 0.0;
}

}  // namespace

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(const CollisionWorld& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

namespace {

CollisionWorld::Impl::Obstacle convexObstacle(const std::string& name,
                                              const std::vector<Eigen::Vector3d>& vertices,
                                              const char* who) {
  requireName(name);
  std::string why;
  const TriangleMesh hull = convexHull(vertices, &why);
  if (hull.empty())
    throw InvalidArgument(std::string("CollisionWorld::") + who + ": obstacle '" + name +
                          "' spans no volume (" + why + ")");
  auto points = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(hull.triangles.size() * 4);
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  auto g = std::make_shared<fcl::Convexd>(points, static_cast<int>(hull.triangles.size()), faces);
  g->computeLocalAABB();
  return {name, g, Pose::Identity(), hull.bounds()};
}

}  // namespace

void CollisionWorld::addConvex(const std::string& name,
                               const std::vector<Eigen::Vector3d>& vertices) {
  impl_->obstacles.push_back(convexObstacle(name, vertices, "addConvex"));
}

void CollisionWorld::attachToTool(const std::string& name,
                                  const std::vector<Eigen::Vector3d>& vertices) {
  impl_->attached.push_back(convexObstacle(name, vertices, "attachToTool"));
}

void CollisionWorld::addBox(const std::string& name, const Pose& pose,
                            const Eigen::Vector3d& size) {
  requireName(name);
  if (!(size.array() > 0.0).all() || !size.allFinite())
    throw InvalidArgument("CollisionWorld::addBox: obstacle '" + name + "' needs positive sizes");
  auto g = std::make_shared<fcl::Boxd>(size);
  g->computeLocalAABB();
  impl_->obstacles.push_back({name, g, pose, boxBounds(pose, size)});
}

void CollisionWorld::addTableSlab(double x_min, double x_max, double y_min, double y_max,
                                  const std::string& name) {
  constexpr double kThickness = 0.1;
  Pose pose = Pose::Identity();
  pose.translation() =
      Eigen::Vector3d(0.5 * (x_min + x_max), 0.5 * (y_min + y_max), -0.5 * kThickness);
  addBox(name, pose, Eigen::Vector3d(x_max - x_min, y_max - y_min, kThickness));
}

void CollisionWorld::allowContact(const std::string& link, const std::string& obstacle) {
  if (link.empty() || obstacle.empty())
    throw InvalidArgument("CollisionWorld::allowContact: empty link or obstacle name");
  impl_->allowed.emplace_back(link, obstacle);
}

void CollisionWorld::add(const CollisionWorld& other) {
  if (&other == this) {
    const CollisionWorld copy(other);
    add(copy);
    return;
  }
  impl_->obstacles.insert(impl_->obstacles.end(), other.impl_->obstacles.begin(),
                          other.impl_->obstacles.end());
  impl_->allowed.insert(impl_->allowed.end(), other.impl_->allowed.begin(),
                        other.impl_->allowed.end());
  impl_->attached.insert(impl_->attached.end(), other.impl_->attached.begin(),
                         other.impl_->attached.end());
}

bool CollisionWorld::remove(const std::string& name) {
  auto& obstacles = impl_->obstacles;
  const auto it = std::find_if(obstacles.begin(), obstacles.end(),
                               [&](const Impl::Obstacle& o) { return o.name == name; });
  if (it == obstacles.end()) return false;
  obstacles.erase(it);
  return true;
}

int CollisionWorld::size() const { return static_cast<int>(impl_->obstacles.size()); }
const std::string& CollisionWorld::name(int index) const {
  return impl_->obstacles.at(static_cast<std::size_t>(index)).name;
}

bool CollisionWorld::armCollides(const kinematics::RobotModel& robot, const Eigen::VectorXd& q,
                                 std::string* what) const {
  ArmChecker checker(robot, *this);
  return checker.collides(q, what);
}

ArmChecker::ArmChecker(const kinematics::RobotModel& robot, const CollisionWorld& world,
                       double padding_m)
    : robot_(robot), world_(world.impl()) {
  robot.requireCollisionGeometry();
  for (const auto& link : robot.linkGeometry()) {
    for (const auto& shape : link.shapes) {
      shapes_.push_back(
          {armGeometry(shape, padding_m), boundingRadius(shape) + padding_m, &link.link});
      holds_.push_back(link.tool ? 1 : 0);
    }
  }
  const std::size_t n = world_.obstacles.size();
  allowed_.assign(shapes_.size() * n, 0);
  for (const auto& [link, obstacle] : world_.allowed)
    for (std::size_t i = 0; i < shapes_.size(); ++i)
      for (std::size_t k = 0; k < n; ++k)
        if (*shapes_[i].link == link && world_.obstacles[k].name == obstacle)
          allowed_[i * n + k] = 1;
}

bool ArmChecker::attachedCollides(std::string* what) {
  const Pose tcp = frames_.back() * robot_.tipToTcp();
  fcl::CollisionRequestd request;
  for (const auto& carried : world_.attached) {
    const Pose pose = tcp * carried.pose;
    for (const auto& obstacle : world_.obstacles) {
      fcl::CollisionResultd result;
      if (fcl::collide(carried.geometry.get(), pose, obstacle.geometry.get(), obstacle.pose,
                       request, result) > 0) {
        if (what) *what = "carried " + carried.name + " vs " + obstacle.name;
        return true;
      }
    }
    for (std::size_t i = 0; i < shapes_.size(); ++i) {
      if (holds_[i]) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(carried.geometry.get(), pose, shapes_[i].geometry.get(), poses_[i], request,
                       result) > 0) {
        if (what) *what = "carried " + carried.name + " vs " + *shapes_[i].link;
        return true;
      }
    }
  }
  return false;
}

bool ArmChecker::collides(const Eigen::VectorXd& q, std::string* what) {
  robot_.collisionPoses(q, &poses_);
  if (!world_.attached.empty()) {
    robot_.jointFrames(q, &frames_);
    if (attachedCollides(what)) return true;
  }
  fcl::CollisionRequestd request;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const Eigen::Vector3d c = poses_[i].translation();
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(shapes_[i].radius);
    const Eigen::AlignedBox3d arm_bounds(c - r, c + r);
    for (std::size_t k = 0; k < world_.obstacles.size(); ++k) {
      const auto& obstacle = world_.obstacles[k];
      if (allowed_[i * world_.obstacles.size() + k] || !arm_bounds.intersects(obstacle.bounds))
        continue;
      fcl::CollisionResultd result;
      if (fcl::collide(shapes_[i].geometry.get(), poses_[i], obstacle.geometry.get(), obstacle.pose,
                       request, result) > 0) {
        if (what) *what = *shapes_[i].link + " vs " + obstacle.name;
        return true;
      }
    }
  }
  return false;
}

bool ArmChecker::segmentCollides(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                 double resolution, std::string* what) {
  const double length = (qb - qa).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution)));
  // Ends first: most blocked segments are caught there cheaply.
  if (collides(qa, what) || collides(qb, what)) return true;
  Eigen::VectorXd q(qa.size());
  for (int i = 1; i < steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    q = (1.0 - t) * qa + t * qb;
    if (collides(q, what)) return true;
  }
  return false;
}

bool segmentCollides(const kinematics::RobotModel& robot, const CollisionWorld& world,
                     const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double resolution_rad,
                     std::string* what) {
  if (!(resolution_rad > 0.0) || !std::isfinite(resolution_rad))
    throw InvalidArgument("segmentCollides: resolution_rad must be positive");
  ArmChecker checker(robot, world);
  return checker.segmentCollides(qa, qb, resolution_rad, what);
}

bool pathCollides(const kinematics::RobotModel& robot, const CollisionWorld& world,
                  const std::vector<Eigen::VectorXd>& path, double resolution_rad,
                  std::string* what, int* failed_index) {
  if (!(resolution_rad > 0.0) || !std::isfinite(resolution_rad))
    throw InvalidArgument("pathCollides: resolution_rad must be positive");
  ArmChecker checker(robot, world);
  if (path.size() == 1 && checker.collides(path.front(), what)) {
    if (failed_index) *failed_index = 0;
    return true;
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (checker.segmentCollides(path[i], path[i + 1], resolution_rad, what)) {
      if (failed_index) *failed_index = static_cast<int>(i);
      return true;
    }
  }
  return false;
}

}  // namespace tableclear::motion
