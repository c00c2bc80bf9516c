// World's images (world.hpp): depth and colour rendered offscreen (offscreen.hpp) from the
// scene camera or another viewpoint, the depth sensor's noise, and the surface textures that give
// stereo matching something to match.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "tableclear/core/error.hpp"
#include "world_impl.hpp"

namespace tableclear::sim {
namespace {

using detail::require;

}  // namespace

void World::Impl::writeTexture(int tex, std::uint32_t salt) {
  const int w = model->tex_width[tex];
  const int h = model->tex_height[tex];
  std::mt19937 rng(options.texture_seed * 7919u + salt);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto grid = [&](int cell) {
    const int gw = w / cell + 2;
    const int gh = h / cell + 2;
    std::vector<double> g(static_cast<size_t>(gw) * static_cast<size_t>(gh));
    for (double& v : g) v = unit(rng);
    return std::make_pair(gw, g);
  };
  const auto coarse = grid(8);
  const auto fine = grid(3);
  mjtByte* rgb = model->tex_rgb + model->tex_adr[tex];
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double value =
          0.4 * coarse.second[static_cast<size_t>((v / 8) * coarse.first + u / 8)] +
          0.4 * fine.second[static_cast<size_t>((v / 3) * fine.first + u / 3)] + 0.2 * unit(rng);
      const auto byte = static_cast<mjtByte>(std::lround(255.0 * (0.35 + 0.65 * value)));
      mjtByte* texel =
          rgb + 3 * (static_cast<size_t>(v) * static_cast<size_t>(w) + static_cast<size_t>(u));
      texel[0] = texel[1] = texel[2] = byte;
    }
  }
}

void World::Impl::writeTextures() {
  writeTexture(id(mjOBJ_TEXTURE, detail::kTableTexture), 0);
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    writeTexture(id(mjOBJ_TEXTURE, detail::objectTextureName(i).c_str()),
                 static_cast<std::uint32_t>(i + 1));
  }
}

void World::render(DepthFrame* depth, RgbImage* rgb) {
  const Camera& cam = impl_->scene.camera;
  ViewCamera view;
  view.optical_to_scene = cameraPose(cam);
  view.width = cam.width;
  view.height = cam.height;
  view.fovy_deg = cam.fovy_deg;
  renderImpl(view, depth, rgb, /*scene_camera=*/true, nullptr, nullptr);
}

void World::renderView(const ViewCamera& view, DepthFrame* depth, RgbImage* rgb,
                       const Pose* chessboard_to_scene, const Eigen::VectorXd* arm_configuration) {
  const Camera& cam = impl_->scene.camera;
  require(view.width >= 1 && view.width <= cam.width,
          "ViewCamera::width must be in [1, the scene camera's width]", view.width);
  require(view.height >= 1 && view.height <= cam.height,
          "ViewCamera::height must be in [1, the scene camera's height]", view.height);
  require(std::isfinite(view.fovy_deg) && view.fovy_deg > 1 && view.fovy_deg < 170,
          "ViewCamera::fovy_deg must be in (1, 170)", view.fovy_deg);
  require(view.optical_to_scene.matrix().allFinite(), "ViewCamera::optical_to_scene must be finite",
          0.0);
  if (chessboard_to_scene) {
    if (!impl_->options.chessboard.enabled) {
      throw InvalidArgument(
          "renderView: a chessboard pose, but SimOptions::chessboard is not enabled");
    }
    require(chessboard_to_scene->matrix().allFinite(),
            "renderView: the chessboard pose must be finite", 0.0);
  }
  if (arm_configuration) {
    if (!impl_->arm)
      throw InvalidArgument("renderView: an arm configuration, but the world has no arm");
    require(arm_configuration->size() == impl_->arm->dof(),
            "renderView: the arm configuration must have the robot's dof entries",
            static_cast<double>(arm_configuration->size()));
    require(arm_configuration->allFinite(), "renderView: the arm configuration must be finite",
            0.0);
  }
  renderImpl(view, depth, rgb, /*scene_camera=*/false, chessboard_to_scene, arm_configuration);
}

void World::renderImpl(const ViewCamera& view, DepthFrame* depth, RgbImage* rgb, bool scene_camera,
                       const Pose* chessboard_to_scene, const Eigen::VectorXd* arm_configuration) {
  Impl& w = *impl_;
  const Camera& cam = w.scene.camera;
  if (!w.gl) {
    w.gl = std::make_unique<detail::Offscreen>(w.model, cam.width, cam.height, w.camera);
  }
  // Geometry at the current state (mj_step leaves the positions it started from). Computed in
  // a copy: running mj_kinematics on the live data was seen to change later steps' results in
  // their last bits, and rendering must leave the physics bit-identical.
  if (!w.render_data) w.render_data.reset(mj_makeData(w.model));
  mj_copyData(w.render_data.get(), w.model, w.data);
  if (w.chessboard_mocap >= 0 && chessboard_to_scene) {
    Eigen::Map<Eigen::Vector3d>(w.render_data->mocap_pos + 3 * w.chessboard_mocap) =
        chessboard_to_scene->translation();
    const Eigen::Quaterniond q(chessboard_to_scene->linear());
    double* mq = w.render_data->mocap_quat + 4 * w.chessboard_mocap;
    mq[0] = q.w();
    mq[1] = q.x();
    mq[2] = q.y();
    mq[3] = q.z();
  }
  if (w.arm && arm_configuration) w.arm->writePositions(w.render_data.get(), *arm_configuration);
  mj_kinematics(w.model, w.render_data.get());
  mj_camlight(w.model, w.render_data.get());
  // Another viewpoint: the scene camera moved (in the copy) to the view's pose. MuJoCo's camera
  // looks along its −z with +y up; the optical frame looks along +z with +y down.
  const double saved_fovy = w.model->cam_fovy[w.camera];
  if (!scene_camera) {
    Eigen::Matrix3d mj_axes = view.optical_to_scene.linear();
    mj_axes.col(1) = -mj_axes.col(1);
    mj_axes.col(2) = -mj_axes.col(2);
    Eigen::Map<Eigen::Vector3d>(w.render_data->cam_xpos + 3 * w.camera) =
        view.optical_to_scene.translation();
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(w.render_data->cam_xmat +
                                                             9 * w.camera) = mj_axes;
    w.model->cam_fovy[w.camera] = view.fovy_deg;
  }
  const int width = view.width;
  const int height = view.height;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<unsigned char> gl_rgb(rgb ? 3 * pixels : 0);
  std::vector<float> gl_depth(depth ? pixels : 0);
  try {
    w.gl->render(w.model, w.render_data.get(), rgb ? gl_rgb.data() : nullptr,
                 depth ? gl_depth.data() : nullptr, width, height);
  } catch (...) {
    w.model->cam_fovy[w.camera] = saved_fovy;
    throw;
  }
  w.model->cam_fovy[w.camera] = saved_fovy;

  // OpenGL rows start at the bottom of the image; ours at the top.
  if (rgb) {
    rgb->width = width;
    rgb->height = height;
    rgb->rgb.resize(3 * pixels);
    const size_t row = 3 * static_cast<size_t>(width);
    for (int v = 0; v < height; ++v) {
      std::memcpy(rgb->rgb.data() + static_cast<size_t>(v) * row,
                  gl_rgb.data() + static_cast<size_t>(height - 1 - v) * row, row);
    }
  }
  if (depth) {
    // Window depth d ∈ [0, 1] of a perspective projection → eye-space (optical) z:
    // z = n / (1 − d·(1 − n/f)); d = 1 is the cleared background: no return.
    const double n = w.model->vis.map.znear * w.model->stat.extent;
    const double f = w.model->vis.map.zfar * w.model->stat.extent;
    depth->intrinsics = CameraIntrinsics::fromFovy(width, height, view.fovy_deg);
    depth->camera_to_scene = view.optical_to_scene;
    depth->depth_m.resize(pixels);
    for (int v = 0; v < height; ++v) {
      const float* src =
          gl_depth.data() + static_cast<size_t>(height - 1 - v) * static_cast<size_t>(width);
      float* dst = depth->depth_m.data() + static_cast<size_t>(v) * static_cast<size_t>(width);
      for (int u = 0; u < width; ++u) {
        const double d = src[u];
        dst[u] = d >= 1.0 ? std::numeric_limits<float>::quiet_NaN()
                          : static_cast<float>(n / (1.0 - d * (1.0 - n / f)));
      }
    }
    // Sensor noise: the one place it is applied to simulated depth; frame k uses seed + k.
    // Other views are exact (a stereo rig's depth comes from matching, not from this model).
    if (scene_camera) {
      if (w.options.camera.noise.enabled) {
        DepthNoiseOptions noise = w.options.camera.noise;
        noise.seed += w.depth_renders;
        applyDepthNoise(*depth, noise);
      }
      ++w.depth_renders;
    }
  }
}

DepthFrame World::renderDepth() {
  DepthFrame frame;
  render(&frame, nullptr);
  return frame;
}

RgbImage World::renderRgb() {
  RgbImage image;
  render(nullptr, &image);
  return image;
}

}  // namespace tableclear::sim
