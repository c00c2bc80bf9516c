#pragma once
/// \file depth_camera.hpp
/// A virtual depth camera: ray-casts a Scene's ground truth (its objects and the table top) into
/// an organised depth image, with a Kinect-like noise model. It feeds perception in tests and
/// benchmarks without any sensor, and needs no PCL.
///
/// Frames. The camera optical frame is the usual one of depth sensors and of PCL's captures:
/// z forward along the optical axis, x right, y down in the image, metres. `cameraPose()` gives
/// the optical frame in the scene frame (camera → scene).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/pose.hpp"
#include "tableclear/core/scene.hpp"

namespace tableclear {

/// Pinhole intrinsics, pixels. Pixel (u, v) with u the column, v the row; its centre is at
/// (u, v) itself, so the ray of pixel (u, v) passes through ((u − cx)/fx, (v − cy)/fy, 1).
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 579.4;
  double fy = 579.4;
  double cx = 319.5;
  double cy = 239.5;

  /// Square pixels with the vertical field of view `fovy_deg` and the principal point centred.
  static CameraIntrinsics fromFovy(int width, int height, double fovy_deg);
  /// True if `p` (camera optical frame) is in front of the camera and projects at least
  /// `margin_px` pixels inside the image.
  bool projectsInside(const Eigen::Vector3d& p, double margin_px) const;
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// Camera optical frame in the scene frame for a camera at `camera.xyz` looking at
/// `camera.look_at`. Image "up" is scene +z projected on the image plane; for a camera looking
/// within 8° of straight down it is scene +y instead, so that the image's wider axis (columns,
/// left to right) runs along scene +x, the table's depth away from the robot.
/// \throws InvalidArgument when xyz == look_at.
Pose cameraPose(const Camera& camera);

/// Kinect-like depth noise (Khoshelham & Elberink 2012; Nguyen, Izadi & Lovell 2012).
/// Applied in this order: axial Gaussian noise, disparity quantisation, missing pixels.
struct DepthNoiseOptions {
  bool enabled = true;  ///< false: exact depths (still NaN where nothing is hit)
  /// Axial σ(z) = sigma_base_m + sigma_quadratic · (z − sigma_z0_m)², metres.
  double sigma_base_m = 0.0012;
  double sigma_quadratic = 0.0019;  ///< 1/m
  double sigma_z0_m = 0.4;
  /// Depth is quantised as a structured-light sensor quantises disparity: disparity =
  /// baseline·fx / z, rounded to multiples of `disparity_step_px`. 0 disables.
  double baseline_m = 0.075;
  double disparity_step_px = 0.125;
  /// A pixel whose depth differs from a 4-neighbour's by more than this is at a depth edge and
  /// is dropped with probability `edge_dropout` (shadowing and mixed pixels).
  double edge_jump_m = 0.01;
  double edge_dropout = 0.7;
  double random_dropout = 0.002;  ///< any other pixel is dropped with this probability
  double min_range_m = 0.4;       ///< nearer surfaces give no depth
  double max_range_m = 4.0;       ///< farther surfaces give no depth
  std::uint32_t seed = 1;         ///< every random choice comes from this seed
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// The colour the ray caster gives its frames (DepthFrame::rgb). Each pixel takes the colour of
/// what its ray hits — an object's rgba, the table a neutral grey — shaded by one directional
/// light from above the camera: c · (ambient + (1 − ambient) · max(0, n·l)), n the surface
/// normal, l the unit vector from the camera's look_at point to 1 m above the camera. So tops
/// are lit alike and side faces darker, as under a ceiling light. Pixels with no return are
/// black. With DepthNoiseOptions::enabled each channel also gets nearly Gaussian noise (a sum of
/// four uniforms) of σ `sigma_8bit` (8-bit units), from its own generator seeded by
/// DepthNoiseOptions::seed: the depth noise is the same with or without colour.
struct RenderColourOptions {
  bool enabled = true;       ///< false: no colour (DepthFrame::rgb empty), a depth-only sensor
  double table_grey = 0.55;  ///< the table's r = g = b, in [0, 1]
  double ambient = 0.35;     ///< in [0, 1]: the light of a face turned away from the light
  double sigma_8bit = 2.0;   ///< colour noise per channel, in 8-bit units
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// One organised depth image. depth_m[v·width + u] is the depth (optical z, m) of pixel (u, v),
/// NaN where there is no return.
struct DepthFrame {
  CameraIntrinsics intrinsics;
  Pose camera_to_scene = Pose::Identity();
  std::vector<float> depth_m;
  /// Colour registered to the depth image, 3 bytes (r, g, b) per pixel in the same order, or
  /// empty when the sensor gives none (an RGB-D camera gives both; the ray caster only depth).
  std::vector<std::uint8_t> rgb;

  /// The point of pixel (u, v) in the camera optical frame (NaNs when there is no return).
  Eigen::Vector3f pointInCamera(int u, int v) const;
  /// All pixels' points, row-major (width·height of them, NaN where there is no return), in the
  /// camera optical frame or, with `scene_frame`, transformed by camera_to_scene.
  std::vector<Eigen::Vector3f> points(bool scene_frame = false) const;
};

/// Applies the noise model to an exact depth image in place (NaN stays NaN): what renderDepth
/// does after ray casting, and what the simulator's rendered frames go through. Deterministic
/// for a given seed. \throws InvalidArgument for invalid options or an image whose size
/// does not match its intrinsics.
void applyDepthNoise(DepthFrame& frame, const DepthNoiseOptions& noise);

/// Renders what an RGB-D camera at `camera` sees of `scene`: every pixel's ray hits the nearest
/// object, else the table top (z = 0 inside the table rectangle), else nothing (NaN); its colour
/// is that surface's, shaded (RenderColourOptions; `colour.enabled = false` for depth only).
/// \param[in] intrinsics image size and pinhole; use CameraIntrinsics::fromFovy(camera) for the
///   scene's own camera.
/// Deterministic for a given seed.
DepthFrame renderDepth(const Scene& scene, const Camera& camera, const CameraIntrinsics& intrinsics,
                       const DepthNoiseOptions& noise = {}, const RenderColourOptions& colour = {});

/// Same, with the scene's own camera (Scene::camera: a scene file without one gets Camera's
/// default, the thesis's Kinect pose).
DepthFrame renderDepth(const Scene& scene, const DepthNoiseOptions& noise = {},
                       const RenderColourOptions& colour = {});

}  // namespace tableclear
