#include "offscreen.hpp"

#include <string>
#include <vector>

#include <GL/osmesa.h>

#include "model_builder.hpp"
#include "mujoco_errors.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::sim::detail {

struct Offscreen::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  ///< OSMesa's own colour buffer (MuJoCo draws in its FBO)
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext render;
  bool scene_made = false;
  bool render_made = false;

  void makeCurrent(int width, int height) {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw RenderError("sim: OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                        std::to_string(height) + " buffer");
    }
  }

  ~Gl() {
    if (context && render_made) {
      // mjr_freeContext deletes GL objects: our context must be current.
      if (OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
        mjr_freeContext(&render);
    }
    if (scene_made) mjv_freeScene(&scene);
    if (context) OSMesaDestroyContext(context);
  }
};

Offscreen::Offscreen(const mjModel* model, int width, int height, int camera_id)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  installMujocoHandlers();
  // RGBA colour, 24-bit depth, 8-bit stencil, no accumulation buffer.
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->context) {
    throw RenderError(
        "sim: could not create an OSMesa (software OpenGL) context; is libOSMesa installed and "
        "working (Debian: libosmesa6)?");
  }
  gl_->buffer.assign(static_cast<size_t>(width) * static_cast<size_t>(height) * 4, 0);
  gl_->makeCurrent(width, height);
  try {
    mjv_defaultScene(&gl_->scene);
    mjv_makeScene(model, &gl_->scene, 1000);
    gl_->scene_made = true;
    mjv_defaultOption(&gl_->option);
    for (int g = 0; g < mjNGROUP; ++g) gl_->option.geomgroup[g] = 1;
    gl_->option.geomgroup[kGroupGripper] = 0;
    gl_->option.geomgroup[kGroupFloor] = 0;
    gl_->option.geomgroup[kGroupContact] = 0;
    mjv_defaultCamera(&gl_->camera);
    gl_->camera.type = mjCAMERA_FIXED;
    gl_->camera.fixedcamid = camera_id;
    mjr_defaultContext(&gl_->render);
    mjr_makeContext(model, &gl_->render, mjFONTSCALE_100);
    gl_->render_made = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &gl_->render);
    if (gl_->render.currentBuffer != mjFB_OFFSCREEN) {
      throw RenderError("sim: MuJoCo's offscreen framebuffer is not supported by this OpenGL");
    }
    if (gl_->render.offWidth < width || gl_->render.offHeight < height) {
      throw RenderError("sim: MuJoCo's offscreen buffer (" + std::to_string(gl_->render.offWidth) +
                        "x" + std::to_string(gl_->render.offHeight) +
                        ") is smaller than the camera");
    }
  } catch (const MujocoError& e) {
    throw RenderError(std::string("sim: MuJoCo's renderer could not start under OSMesa: ") +
                      e.what());
  }
}

Offscreen::~Offscreen() = default;

void Offscreen::render(const mjModel* model, mjData* data, unsigned char* rgb, float* depth,
                       int width, int height) {
  gl_->makeCurrent(width_, height_);
  mjv_updateScene(model, data, &gl_->option, nullptr, &gl_->camera, mjCAT_ALL, &gl_->scene);
  gl_->scene.flags[mjRND_SHADOW] = 0;
  gl_->scene.flags[mjRND_REFLECTION] = 0;
  gl_->scene.flags[mjRND_SKYBOX] = 0;
  gl_->scene.flags[mjRND_FOG] = 0;
  gl_->scene.flags[mjRND_HAZE] = 0;
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->render);
  const mjrRect viewport{0, 0, width > 0 ? width : width_, height > 0 ? height : height_};
  mjr_render(viewport, &gl_->scene, &gl_->render);
  mjr_readPixels(rgb, depth, viewport, &gl_->render);
}

}  // namespace tableclear::sim::detail
