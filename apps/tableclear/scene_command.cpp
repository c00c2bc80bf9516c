// `tableclear scene generate`: a seeded cluttered scene (core/random_scene.hpp,
// generateClutteredScene) or, with --designed KIND, a designed one (core/designed_scenes.hpp)
// written as a tableclear-scene/1 file.

#include <filesystem>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "tableclear/core/designed_scenes.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/random_scene.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear::cli {
namespace {

struct GenerateArgs {
  int objects = 5;
  std::string designed;  ///< an arrangement's name, or empty for a cluttered scene
  std::uint32_t seed = 1;
  std::string out;
  double stack_fraction = 0.1;
  double min_across_m = ClutterSceneOptions{}.across_min_m;
  bool quiet = false;
};

Scene generate(const GenerateArgs& args) {
  if (!args.designed.empty())
    return generateDesignedScene(arrangementFromName(args.designed), args.seed);
  ClutterSceneOptions options;
  options.objects = args.objects;
  options.stack_fraction = args.stack_fraction;
  options.across_min_m = args.min_across_m;
  return generateClutteredScene(args.seed, options);
}

int runGenerate(const GenerateArgs& args) {
  Scene scene;
  try {
    scene = generate(args);
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, e.what());
  } catch (const std::runtime_error& e) {
    throw InputError(ExitCode::kUsage, e.what());
  }
  const std::filesystem::path out(args.out);
  if (out.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(out.parent_path(), ec);
    if (ec)
      throw InputError(ExitCode::kOutputError,
                       "cannot create the folder of " + args.out + ": " + ec.message());
  }
  writeFileAtomically(args.out, sceneToJson(scene));
  if (!args.quiet) {
    int stacked = 0, cylinders = 0;
    for (const auto& o : scene.objects) {
      const double bottom =
          o.pose.translation().z() - 0.5 * (o.shape == ShapeType::kBox ? o.size.z() : o.length);
      stacked += bottom > 1e-3 ? 1 : 0;  // designed scenes start 0.3 mm up
      cylinders += o.shape == ShapeType::kCylinder ? 1 : 0;
    }
    fmt::print("wrote {}: scene '{}', {} objects ({} cylinders, {} stacked)\n", args.out,
               scene.name, scene.objects.size(), cylinders, stacked);
  }
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

Command addSceneCommand(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* scene = app.add_subcommand("scene", "Scene files: generate seeded cluttered scenes");
  scene->require_subcommand(1);
  CLI::App* gen = scene->add_subcommand("generate",
                                        "Write a cluttered scene: boxes lying flat and standing "
                                        "cylinders (3-7 cm across, 4-15 cm long), packed "
                                        "in front of the arm (x 0.35-0.85, y +-0.25, within 0.75 m "
                                        "of J1) with gaps of 0-2 cm; deterministic per seed");
  CLI::Option* objects =
      gen->add_option("--objects", args->objects, "number of objects")->check(CLI::Range(1, 64));
  CLI::Option* designed =
      gen->add_option("--designed", args->designed,
                      "a designed arrangement instead of clutter (5-8 objects): packed-block, "
                      "long-across, near-edge or colliding-pair (docs/loop.md#designed-scenes)");
  objects->excludes(designed);
  designed->excludes(objects);
  gen->add_option("--seed", args->seed, "random seed (same seed, same scene)")
      ->capture_default_str();
  gen->add_option("--out", args->out, "tableclear-scene/1 file to write")->required();
  gen->add_option("--stack-fraction", args->stack_fraction,
                  "share of the objects put on top of a box (0 to 0.5; round(F*N) of them), e.g. "
                  "0.2 stacks 2 of 10")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  gen->add_option("--min-across", args->min_across_m,
                  "smallest width (box) / diameter (cylinder), m (up to 0.07)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.07));
  gen->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  return [args, objects, designed] {
    if (objects->count() == 0 && designed->count() == 0)
      throw InputError(ExitCode::kUsage, "scene generate: give --objects N or --designed KIND");
    return runGenerate(*args);
  };
}

}  // namespace tableclear::cli
