#pragma once
/// \file offscreen.hpp
/// (internal) Headless rendering of a MuJoCo model through OSMesa: a software OpenGL context on
/// our own buffer, MuJoCo's offscreen framebuffer inside it.

#include <memory>

#include <mujoco/mujoco.h>

namespace tableclear::sim::detail {

class Offscreen {
 public:
  /// \throws RenderError when OSMesa or MuJoCo's renderer cannot start.
  Offscreen(const mjModel* model, int width, int height, int camera_id);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

  /// Renders the current d->geom_xpos / xmat (the caller runs mj_kinematics first) and reads the
  /// pixels back as OpenGL gives them: rows bottom first; depth is the window z in [0, 1], 1 where
  /// nothing was drawn. Either pointer may be null.
  /// \param[out] rgb 3·width·height bytes \param[out] depth width·height floats
  /// \param[in] width,height the viewport (≤ the buffer's size; the buffer's by default)
  void render(const mjModel* model, mjData* data, unsigned char* rgb, float* depth, int width = 0,
              int height = 0);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_;
  int height_;
};

}  // namespace tableclear::sim::detail
