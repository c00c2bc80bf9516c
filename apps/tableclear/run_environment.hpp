#pragma once
// The environments `tableclear run` can act in.

#include <memory>
#include <string>
#include <vector>

#include "tableclear/core/depth_camera.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/pipeline/loop.hpp"

namespace tableclear::cli {

/// "mujoco", "kinematic".
std::vector<std::string> environmentKinds();

/// \param[in] noise the camera's noise model (its seed included)
std::unique_ptr<pipeline::Environment> makeEnvironment(const std::string& kind, const Scene& scene,
                                                       const DepthNoiseOptions& noise, bool quiet);

}  // namespace tableclear::cli
