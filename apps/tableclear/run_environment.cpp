#include "run_environment.hpp"

#include <cstdio>

#include "tableclear/core/error.hpp"
#include "tableclear/pipeline/kinematic_environment.hpp"
#include "tableclear/pipeline/sim_environment.hpp"

namespace tableclear::cli {

std::vector<std::string> environmentKinds() { return {"mujoco", "kinematic"}; }

std::unique_ptr<pipeline::Environment> makeEnvironment(const std::string& kind, const Scene& scene,
                                                       const DepthNoiseOptions& noise, bool quiet) {
  if (kind == "kinematic") return std::make_unique<pipeline::KinematicEnvironment>(scene, noise);
  if (kind == "mujoco") {
    auto env = std::make_unique<pipeline::SimEnvironment>(scene, sim::SimOptions{}, noise);
    if (!quiet) {
      for (const auto& note : env->world().notes()) std::printf("sim: %s\n", note.c_str());
    }
    return env;
  }
  throw InputError(ExitCode::kUsage, "physics '" + kind + "' is not available in this build");
}

}  // namespace tableclear::cli
