#include "tableclear/core/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include <Eigen/Eigenvalues>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace tableclear {

TriangleMesh TriangleMesh::transformed(const Pose& pose) const {
  TriangleMesh out;
  out.triangles = triangles;
  out.vertices.reserve(vertices.size());
  for (const auto& v : vertices) out.vertices.push_back(pose * v);
  return out;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

double TriangleMesh::volume() const {
  double six_volume = 0.0;
  for (const auto& t : triangles) {
    six_volume += vertices[static_cast<size_t>(t[0])].dot(
        vertices[static_cast<size_t>(t[1])].cross(vertices[static_cast<size_t>(t[2])]));
  }
  return six_volume / 6.0;
}

TriangleMesh boxMesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  // Two counter-clockwise (outward) triangles per face.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(f[0], f[1], f[2]);
    mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

namespace {

/// Qhull writes diagnostics for degenerate input to its error stream; we report those through
/// `why` instead, so its stream goes to /dev/null.
FILE* qhullErrorSink() {
  static FILE* sink = std::fopen("/dev/null", "w");
  return sink;
}

/// Smallest singular value of the centred points relative to the largest: 0 for flat sets.
double flatness(const std::vector<Eigen::Vector3d>& points, int dims) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  if (dims == 2) cov.row(2).setZero(), cov.col(2).setZero();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);
  if (ev(2) <= 0.0) return 0.0;
  return std::sqrt(ev(3 - dims) / ev(2));
}

}  // namespace

TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points, std::string* why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return TriangleMesh{};
  };
  if (points.size() < 4) return fail("fewer than 4 points");
  if (flatness(points, 3) < 1e-6) return fail("points span no volume (coplanar or collinear)");

  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});

  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, qhullErrorSink());
  char options[] = "qhull Qt";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                  options, nullptr, qhullErrorSink());
  TriangleMesh mesh;
  if (status == 0) {
    std::unordered_map<int, int> index;  // qhull point id -> mesh vertex
    auto vertexIndex = [&](vertexT* v) {
      const int id = qh_pointid(qh, v->point);
      auto [it, inserted] = index.emplace(id, static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.push_back(points[static_cast<size_t>(id)]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      if (qh_setsize(qh, facet->vertices) != 3) continue;  // "Qt" makes every facet a triangle
      int tri[3];
      for (int k = 0; k < 3; ++k) {
        tri[k] = vertexIndex(static_cast<vertexT*>(facet->vertices->e[k].p));
      }
      const auto& a = mesh.vertices[static_cast<size_t>(tri[0])];
      const auto& b = mesh.vertices[static_cast<size_t>(tri[1])];
      const auto& c = mesh.vertices[static_cast<size_t>(tri[2])];
      const Eigen::Vector3d outward(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((b - a).cross(c - a).dot(outward) < 0) std::swap(tri[1], tri[2]);
      mesh.triangles.emplace_back(tri[0], tri[1], tri[2]);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (status != 0 || mesh.triangles.empty()) return fail("qhull failed on the points");
  return mesh;
}

std::vector<Eigen::Vector2d> convexHull2d(const std::vector<Eigen::Vector2d>& points,
                                          std::string* why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return std::vector<Eigen::Vector2d>{};
  };
  if (points.size() < 3) return fail("fewer than 3 points");
  std::vector<Eigen::Vector3d> lifted;
  lifted.reserve(points.size());
  for (const auto& p : points) lifted.emplace_back(p.x(), p.y(), 0.0);
  if (flatness(lifted, 2) < 1e-6) return fail("points are collinear");

  std::vector<double> coords;
  coords.reserve(points.size() * 2);
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, qhullErrorSink());
  char options[] = "qhull";
  const int status = qh_new_qhull(qh, 2, static_cast<int>(points.size()), coords.data(), False,
                                  options, nullptr, qhullErrorSink());
  std::vector<Eigen::Vector2d> hull;
  if (status == 0) {
    vertexT* vertex;
    FORALLvertices { hull.push_back(points[static_cast<size_t>(qh_pointid(qh, vertex->point))]); }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (status != 0 || hull.size() < 3) return fail("qhull failed on the points");
  // Qhull lists 2-D hull vertices in no particular order: sort them counter-clockwise.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : hull) c += p;
  c /= static_cast<double>(hull.size());
  std::sort(hull.begin(), hull.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x());
  });
  return hull;
}

}  // namespace tableclear
