#include "tableclear/core/depth_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "tableclear/core/error.hpp"
#include "tableclear/core/raycast.hpp"

namespace tableclear {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw InvalidArgument(what + ", got " + std::to_string(value));
}

}  // namespace

CameraIntrinsics CameraIntrinsics::fromFovy(int width, int height, double fovy_deg) {
  require(width > 0 && height > 0, "CameraIntrinsics: width and height must be > 0",
          width * 1.0 * height);
  require(fovy_deg > 0 && fovy_deg < 180, "CameraIntrinsics: fovy_deg must be in (0, 180)",
          fovy_deg);
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

bool CameraIntrinsics::projectsInside(const Eigen::Vector3d& p, double margin_px) const {
  if (!(p.z() > 0)) return false;
  const double u = fx * p.x() / p.z() + cx;
  const double v = fy * p.y() / p.z() + cy;
  return u >= margin_px && v >= margin_px && u <= width - 1 - margin_px &&
         v <= height - 1 - margin_px;
}

void CameraIntrinsics::validate() const {
  require(width > 0 && width <= 100000, "CameraIntrinsics::width must be in [1, 100000]", width);
  require(height > 0 && height <= 100000, "CameraIntrinsics::height must be in [1, 100000]",
          height);
  require(std::isfinite(fx) && fx > 0, "CameraIntrinsics::fx must be > 0", fx);
  require(std::isfinite(fy) && fy > 0, "CameraIntrinsics::fy must be > 0", fy);
  require(std::isfinite(cx), "CameraIntrinsics::cx must be finite", cx);
  require(std::isfinite(cy), "CameraIntrinsics::cy must be finite", cy);
}

void DepthNoiseOptions::validate() const {
  require(sigma_base_m >= 0 && sigma_base_m < 0.1,
          "DepthNoiseOptions::sigma_base_m must be in [0, 0.1)", sigma_base_m);
  require(sigma_quadratic >= 0 && sigma_quadratic < 1,
          "DepthNoiseOptions::sigma_quadratic must be in [0, 1)", sigma_quadratic);
  require(std::isfinite(sigma_z0_m), "DepthNoiseOptions::sigma_z0_m must be finite", sigma_z0_m);
  require(baseline_m > 0 && baseline_m < 10, "DepthNoiseOptions::baseline_m must be in (0, 10)",
          baseline_m);
  require(disparity_step_px >= 0 && disparity_step_px < 10,
          "DepthNoiseOptions::disparity_step_px must be in [0, 10)", disparity_step_px);
  require(edge_jump_m > 0, "DepthNoiseOptions::edge_jump_m must be > 0", edge_jump_m);
  require(edge_dropout >= 0 && edge_dropout <= 1,
          "DepthNoiseOptions::edge_dropout must be in [0, 1]", edge_dropout);
  require(random_dropout >= 0 && random_dropout <= 1,
          "DepthNoiseOptions::random_dropout must be in [0, 1]", random_dropout);
  require(min_range_m >= 0 && min_range_m < max_range_m,
          "DepthNoiseOptions::min_range_m must be in [0, max_range_m)", min_range_m);
}

Pose cameraPose(const Camera& camera) {
  const Eigen::Vector3d view = camera.look_at - camera.xyz;
  if (!(view.norm() > 1e-9)) {
    throw InvalidArgument("camera: xyz and look_at must differ");
  }
  const Eigen::Vector3d z = view.normalized();
  // Image up is scene +z where the camera looks across the scene; looking (nearly) straight
  // down it is +y, so the wider image axis covers x, the table's depth away from the robot.
  Eigen::Vector3d up_ref = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up_ref)) > 0.99) up_ref = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d up = (up_ref - up_ref.dot(z) * z).normalized();
  const Eigen::Vector3d y = -up;  // image rows grow downwards
  const Eigen::Vector3d x = y.cross(z);
  Pose pose = Pose::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = camera.xyz;
  return pose;
}

Eigen::Vector3f DepthFrame::pointInCamera(int u, int v) const {
  const float z = depth_m[static_cast<size_t>(v) * static_cast<size_t>(intrinsics.width) +
                          static_cast<size_t>(u)];
  if (!std::isfinite(z)) return Eigen::Vector3f::Constant(kNaN);
  return {static_cast<float>((u - intrinsics.cx) / intrinsics.fx) * z,
          static_cast<float>((v - intrinsics.cy) / intrinsics.fy) * z, z};
}

std::vector<Eigen::Vector3f> DepthFrame::points(bool scene_frame) const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(depth_m.size());
  const Eigen::Matrix3f r = camera_to_scene.linear().cast<float>();
  const Eigen::Vector3f t = camera_to_scene.translation().cast<float>();
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3f p = pointInCamera(u, v);
      out.push_back(scene_frame && std::isfinite(p.z()) ? Eigen::Vector3f(r * p + t) : p);
    }
  }
  return out;
}

void applyDepthNoise(DepthFrame& frame, const DepthNoiseOptions& noise) {
  noise.validate();
  if (!noise.enabled) return;
  const CameraIntrinsics& intrinsics = frame.intrinsics;
  const int w = intrinsics.width, h = intrinsics.height;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  if (frame.depth_m.size() != n) {
    throw InvalidArgument("applyDepthNoise: depth image has " +
                          std::to_string(frame.depth_m.size()) + " pixels, intrinsics say " +
                          std::to_string(n));
  }
  const std::vector<float> exact = frame.depth_m;
  std::mt19937 rng(noise.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double fb = noise.baseline_m * intrinsics.fx;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(w) + static_cast<size_t>(u);
      double z = exact[i];
      frame.depth_m[i] = kNaN;
      if (!std::isfinite(z)) continue;
      // Draw every random number for every pixel, so one pixel's fate does not shift the
      // others' (a change in the scene changes the noise only where the scene changed).
      const double g = gauss(rng);
      const double drop = uniform(rng);
      bool edge = false;
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4 && !edge; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const double zn =
            exact[static_cast<size_t>(vv) * static_cast<size_t>(w) + static_cast<size_t>(uu)];
        edge = !std::isfinite(zn) || std::abs(zn - z) > noise.edge_jump_m;
      }
      if (drop < (edge ? noise.edge_dropout : noise.random_dropout)) continue;
      if (z < noise.min_range_m || z > noise.max_range_m) continue;
      const double dz = z - noise.sigma_z0_m;
      z += g * (noise.sigma_base_m + noise.sigma_quadratic * dz * dz);
      if (noise.disparity_step_px > 0 && z > 0) {
        const double disparity =
            std::round(fb / z / noise.disparity_step_px) * noise.disparity_step_px;
        if (disparity <= 0) continue;
        z = fb / disparity;
      }
      frame.depth_m[i] = static_cast<float>(z);
    }
  }
}

namespace {

/// What each pixel's ray hits: the exact depth (NaN: nothing), and the shaded colour in [0, 1]
/// (black where nothing is hit).
struct RayCastImage {
  std::vector<double> depth;
  std::vector<Eigen::Vector3f> colour;
};

RayCastImage castRays(const Scene& scene, const Camera& camera, const Pose& camera_to_scene,
                      const CameraIntrinsics& intrinsics, const RenderColourOptions& colour) {
  const int w = intrinsics.width, h = intrinsics.height;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  RayCastImage out;
  out.depth.assign(n, std::numeric_limits<double>::quiet_NaN());
  if (colour.enabled) out.colour.assign(n, Eigen::Vector3f::Zero());
  const SceneRaycaster caster(scene);
  const Eigen::Matrix3d r = camera_to_scene.linear();
  const Eigen::Vector3d origin = camera_to_scene.translation();
  // The light: from the point looked at towards 1 m above the camera.
  Eigen::Vector3d light = camera.xyz + Eigen::Vector3d::UnitZ() - camera.look_at;
  light = light.norm() > 1e-9 ? light.normalized() : Eigen::Vector3d::UnitZ();
  auto shade = [&](const Eigen::Vector3d& base, const Eigen::Vector3d& normal) {
    const double lit = colour.ambient + (1.0 - colour.ambient) * std::max(0.0, normal.dot(light));
    return Eigen::Vector3f((base * lit).cast<float>());
  };
  const Eigen::Vector3d table_rgb = Eigen::Vector3d::Constant(colour.table_grey);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray_cam((u - intrinsics.cx) / intrinsics.fx,
                                    (v - intrinsics.cy) / intrinsics.fy, 1.0);
      const double norm = ray_cam.norm();
      const Eigen::Vector3d dir = r * (ray_cam / norm);
      double t = std::numeric_limits<double>::infinity();
      // The table top: the plane z = 0 inside the table rectangle, seen from above.
      if (dir.z() < -1e-12 && origin.z() > 0) {
        const double tt = -origin.z() / dir.z();
        const Eigen::Vector3d p = origin + tt * dir;
        if (scene.table.contains(p.head<2>())) t = tt;
      }
      const double max_t = std::isfinite(t) ? t : 1e9;
      int object = -1;
      if (const auto hit = caster.cast(origin, dir, max_t); hit && hit->distance <= t) {
        t = hit->distance;
        object = hit->object;
      }
      if (!std::isfinite(t)) continue;
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(w) + static_cast<size_t>(u);
      out.depth[i] = t / norm;
      if (!colour.enabled) continue;
      if (object < 0) {
        out.colour[i] = shade(table_rgb, Eigen::Vector3d::UnitZ());
      } else {
        const Eigen::Vector3d base =
            scene.objects[static_cast<size_t>(object)].rgba.head<3>().cwiseMax(0.0).cwiseMin(1.0);
        out.colour[i] = shade(base, caster.normalAt(object, origin + t * dir, dir));
      }
    }
  }
  return out;
}

/// 8-bit colour of every pixel, with the seeded colour noise when the noise model is on. Every
/// pixel draws its three numbers, so the noise of one pixel does not depend on the others. The
/// noise is the sum of four uniform bytes of one generator output, scaled to σ: nearly Gaussian,
/// and several times cheaper than std::normal_distribution (which made colour cost more than
/// the ray casting).
std::vector<std::uint8_t> colourBytes(const std::vector<Eigen::Vector3f>& colour,
                                      const DepthNoiseOptions& noise,
                                      const RenderColourOptions& options) {
  std::vector<std::uint8_t> rgb(3 * colour.size());
  const bool noisy = noise.enabled && options.sigma_8bit > 0;
  std::mt19937 rng(noise.seed ^ 0x9e3779b9u);  // not the depth noise's sequence
  // Four bytes, each uniform on 0..255: mean 510, σ = 255·sqrt(4/12) (continuous approximation).
  const double scale = options.sigma_8bit / (255.0 * std::sqrt(4.0 / 12.0));
  for (size_t i = 0; i < colour.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      double x = 255.0 * colour[i][c];
      if (noisy) {
        const std::uint32_t r = rng();
        const double sum =
            static_cast<double>((r & 0xffu) + ((r >> 8) & 0xffu) + ((r >> 16) & 0xffu) + (r >> 24));
        x += (sum - 510.0) * scale;
      }
      rgb[3 * i + static_cast<size_t>(c)] =
          static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 255.0)));
    }
  }
  return rgb;
}

}  // namespace

void RenderColourOptions::validate() const {
  require(table_grey >= 0 && table_grey <= 1, "RenderColourOptions::table_grey must be in [0, 1]",
          table_grey);
  require(ambient >= 0 && ambient <= 1, "RenderColourOptions::ambient must be in [0, 1]", ambient);
  require(sigma_8bit >= 0 && sigma_8bit < 100,
          "RenderColourOptions::sigma_8bit must be in [0, 100)", sigma_8bit);
}

DepthFrame renderDepth(const Scene& scene, const Camera& camera, const CameraIntrinsics& intrinsics,
                       const DepthNoiseOptions& noise, const RenderColourOptions& colour) {
  intrinsics.validate();
  noise.validate();
  colour.validate();
  DepthFrame frame;
  frame.intrinsics = intrinsics;
  frame.camera_to_scene = cameraPose(camera);
  const RayCastImage image = castRays(scene, camera, frame.camera_to_scene, intrinsics, colour);
  frame.depth_m.assign(image.depth.size(), kNaN);
  for (size_t i = 0; i < image.depth.size(); ++i) {
    if (std::isfinite(image.depth[i])) frame.depth_m[i] = static_cast<float>(image.depth[i]);
  }
  applyDepthNoise(frame, noise);
  if (colour.enabled) frame.rgb = colourBytes(image.colour, noise, colour);
  return frame;
}

DepthFrame renderDepth(const Scene& scene, const DepthNoiseOptions& noise,
                       const RenderColourOptions& colour) {
  return renderDepth(
      scene, scene.camera,
      CameraIntrinsics::fromFovy(scene.camera.width, scene.camera.height, scene.camera.fovy_deg),
      noise, colour);
}

}  // namespace tableclear
