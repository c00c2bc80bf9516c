// perceive()'s table stage (stages.hpp): RANSAC plane, frame, 2D convex hull.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include "stages.hpp"

namespace tableclear::perception::stages {
namespace {

/// Applies an isometry to every point of a PCL cloud, in place.
void transformInPlace(CloudT* cloud, const Eigen::Isometry3f& t) {
  for (auto& p : *cloud) p.getVector3fMap() = t * p.getVector3fMap();
}

struct PlaneFit {
  pcl::PointIndices::Ptr inliers{new pcl::PointIndices};
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0f;
};

/// Whether a plane (unit normal n, offset d, inliers' centroid) passes the table rules; turns
/// n and d to point up (towards the camera with kTable). Says why not in `why`.
bool passesTableRules(bool up_known, const Eigen::Vector3f& centroid, const PerceptionOptions& o,
                      Eigen::Vector3f* n, float* d, std::string* why) {
  bool ok = false;
  if (up_known) {
    if (n->z() < 0) *n = -*n, *d = -*d;
    ok = std::acos(std::clamp(static_cast<double>(n->z()), -1.0, 1.0)) <=
         o.plane_max_tilt_deg * kDegToRad + 1e-9;
    if (!ok) *why = "the planes found are tilted more than plane_max_tilt_deg from +z";
  } else {
    const Eigen::Vector3f to_camera = -centroid;  // camera at the origin
    if (n->dot(to_camera) < 0) *n = -*n, *d = -*d;
    const double cos_angle = n->dot(to_camera.normalized());
    ok = std::acos(std::clamp(cos_angle, -1.0, 1.0)) <= o.plane_max_view_angle_deg * kDegToRad;
    if (!ok) *why = "the planes found do not face the camera (plane_max_view_angle_deg)";
  }
  return ok;
}

/// `remaining` less the inliers of a rejected plane.
pcl::IndicesPtr withoutInliers(const CloudT& cloud, const pcl::IndicesPtr& remaining,
                               const pcl::PointIndices& inliers) {
  std::vector<char> taken(cloud.size(), 0);
  for (const auto i : inliers.indices) taken[static_cast<std::size_t>(i)] = 1;
  pcl::IndicesPtr rest(new pcl::Indices);
  rest->reserve(remaining->size());
  for (const auto i : *remaining) {
    if (!taken[static_cast<std::size_t>(i)]) rest->push_back(i);
  }
  return rest;
}

/// The largest plane that passes the table rules, trying up to plane_max_tries planes: each
/// rejected plane's inliers are set aside and RANSAC runs again on what is left.
bool findTablePlane(const CloudT::Ptr& cloud, FrameSource frame, const PerceptionOptions& o,
                    PlaneFit* out, std::string* why) {
  pcl::SACSegmentation<PointT> seg;
  seg.setOptimizeCoefficients(true);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(o.plane_threshold_m);
  seg.setMaxIterations(o.plane_max_iterations);
  seg.setInputCloud(cloud);
  const bool up_known = frame != FrameSource::kTable;
  if (up_known) {
    // RANSAC only proposes planes within the tilt limit of scene +z.
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(Eigen::Vector3f::UnitZ());
    seg.setEpsAngle(o.plane_max_tilt_deg * kDegToRad);
  } else {
    seg.setModelType(pcl::SACMODEL_PLANE);
  }
  pcl::IndicesPtr remaining(new pcl::Indices(cloud->size()));
  for (std::size_t i = 0; i < cloud->size(); ++i) (*remaining)[i] = static_cast<pcl::index_t>(i);

  for (int attempt = 0; attempt < o.plane_max_tries; ++attempt) {
    if (static_cast<int>(remaining->size()) < o.plane_min_inliers) break;
    seg.setIndices(remaining);
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.segment(*inliers, coefficients);
    if (static_cast<int>(inliers->indices.size()) < o.plane_min_inliers ||
        coefficients.values.size() != 4) {
      *why = "the largest plane left has " + std::to_string(inliers->indices.size()) +
             " points (at least " + std::to_string(o.plane_min_inliers) + " needed)";
      break;
    }
    Eigen::Vector3f n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    float d = coefficients.values[3];
    const float len = n.norm();
    n /= len;
    d /= len;
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (const auto i : inliers->indices)
      centroid += (*cloud)[static_cast<std::size_t>(i)].getVector3fMap();
    centroid /= static_cast<float>(inliers->indices.size());
    if (passesTableRules(up_known, centroid, o, &n, &d, why)) {
      out->inliers = inliers;
      out->normal = n;
      out->d = d;
      return true;
    }
    // Set this plane aside and look for the next largest.
    remaining = withoutInliers(*cloud, remaining, *inliers);
  }
  if (why->empty()) *why = "no plane found";
  return false;
}

/// Scene frame defined by the table (FrameSource::kTable), as camera → scene.
Pose tableFrame(const Eigen::Vector3d& n, double d) {
  const Eigen::Vector3d origin = -d * n;  // the camera centre (0) projected on the plane
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n.z() * n;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX() - n.x() * n;
  x.normalize();
  const Eigen::Vector3d y = n.cross(x);
  Pose scene_to_camera = Pose::Identity();
  scene_to_camera.linear().col(0) = x;
  scene_to_camera.linear().col(1) = y;
  scene_to_camera.linear().col(2) = n;
  scene_to_camera.translation() = origin;
  return scene_to_camera.inverse();
}

/// The 2D convex hull of the inliers projected on the plane (normal, d).
CloudT::Ptr tableHull(const CloudT::Ptr& cloud, const pcl::PointIndices::Ptr& inliers,
                      const Eigen::Vector3d& normal, double d) {
  pcl::ModelCoefficients::Ptr coefficients(new pcl::ModelCoefficients);
  coefficients->values = {static_cast<float>(normal.x()), static_cast<float>(normal.y()),
                          static_cast<float>(normal.z()), static_cast<float>(d)};
  CloudT::Ptr projected(new CloudT);
  pcl::ProjectInliers<PointT> project;
  project.setModelType(pcl::SACMODEL_PLANE);
  project.setInputCloud(cloud);
  project.setIndices(inliers);
  project.setModelCoefficients(coefficients);
  project.filter(*projected);
  CloudT::Ptr hull(new CloudT);
  pcl::ConvexHull<PointT> chull;
  chull.setDimension(2);
  chull.setInputCloud(projected);
  chull.reconstruct(*hull);
  return hull;
}

/// The hull's points projected on the table, counter-clockwise about the normal, as
/// TablePlane::outline promises.
std::vector<Eigen::Vector3d> tableOutline(const CloudT& hull, const TablePlane& table) {
  std::vector<Eigen::Vector3d> outline;
  for (const auto& p : hull) outline.push_back(table.project(p.getVector3fMap().cast<double>()));
  double area2 = 0.0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    area2 += table.normal.dot(outline[i].cross(outline[(i + 1) % outline.size()]));
  }
  if (area2 < 0) std::reverse(outline.begin(), outline.end());
  return outline;
}

}  // namespace

TableStage tableStage(const CloudT::Ptr& cloud, const PerceptionInput& input,
                      const PerceptionOptions& o) {
  TableStage out;
  PlaneFit plane;
  std::string why;
  if (!findTablePlane(cloud, input.frame, o, &plane, &why)) {
    out.status = PerceptionStatus::kNoTable;
    out.message = "no table plane: " + why;
    return out;
  }
  out.plane_found = true;
  out.inliers = plane.inliers;
  Eigen::Vector3d normal = plane.normal.cast<double>();
  double d = plane.d;
  if (input.frame == FrameSource::kTable) {
    const Pose camera_to_scene = tableFrame(normal, d);
    transformInPlace(cloud.get(), camera_to_scene.cast<float>());
    out.camera_to_scene = camera_to_scene;
    normal = Eigen::Vector3d::UnitZ();
    d = 0.0;
  } else if (input.frame == FrameSource::kCameraPose) {
    out.camera_to_scene = input.camera_to_scene;
  }
  out.table.normal = normal;
  out.table.d = d;
  out.hull = tableHull(cloud, plane.inliers, normal, d);
  if (out.hull->size() < 3) {
    out.status = PerceptionStatus::kNoTable;
    out.message = "no table plane: its inliers are degenerate (no 2D hull)";
    return out;
  }
  out.table.outline = tableOutline(*out.hull, out.table);
  // In-plane axes of the table, for footprints.
  const Eigen::Vector3d n_table = out.table.normal;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n_table.x() * n_table;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - n_table.y() * n_table;
  e1.normalize();
  out.e1 = e1;
  out.e2 = n_table.cross(e1);
  return out;
}

}  // namespace tableclear::perception::stages
