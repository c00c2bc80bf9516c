// Perception scored against ground truth, and the perception benchmark (evaluation.hpp).

#include "tableclear/perception/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "tableclear/core/benchmark_scenes.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/footprint.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/parallel.hpp"
#include "tableclear/core/raycast.hpp"
#include "tableclear/core/scene_io.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/perception/cloud.hpp"

namespace tableclear::perception {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;
using Clock = std::chrono::steady_clock;

/// Footprint areas and pairwise overlaps of truth (rows) and perceived (columns) objects.
struct Overlaps {
  std::vector<double> truth_area, seen_area;
  std::vector<std::vector<double>> inter;  // [truth][seen]
  double iou(std::size_t t, std::size_t s) const {
    const double u = truth_area[t] + seen_area[s] - inter[t][s];
    return u > 0 ? inter[t][s] / u : 0.0;
  }
};

Overlaps overlaps(const std::vector<ObjectModel>& truth, const std::vector<ObjectModel>& seen) {
  std::vector<Polygon> tp, sp;
  Overlaps o;
  for (const auto& m : truth) {
    tp.push_back(polygonFromAbove(m.footprint));
    o.truth_area.push_back(signedArea(tp.back()));
  }
  for (const auto& m : seen) {
    sp.push_back(polygonFromAbove(m.footprint));
    o.seen_area.push_back(signedArea(sp.back()));
  }
  o.inter.assign(truth.size(), std::vector<double>(seen.size(), 0.0));
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (std::size_t s = 0; s < seen.size(); ++s)
      o.inter[t][s] = signedArea(convexOverlap(tp[t], sp[s]));
  }
  return o;
}

/// Greedy one-to-one matching, best IoU first: match[t] = s or −1.
std::vector<int> greedyMatch(const Overlaps& o, double min_iou) {
  const std::size_t nt = o.truth_area.size(), ns = o.seen_area.size();
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < nt; ++t) {
    for (std::size_t s = 0; s < ns; ++s) {
      const double iou = o.iou(t, s);
      if (iou >= min_iou) pairs.emplace_back(-iou, t, s);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> match(nt, -1);
  std::vector<bool> used(ns, false);
  for (const auto& [neg_iou, t, s] : pairs) {
    if (match[t] >= 0 || used[s]) continue;
    match[t] = static_cast<int>(s);
    used[s] = true;
  }
  return match;
}

/// Share of the model's top points (at most ~200 of them, evenly spread) that the camera at `eye`
/// sees: no other object between it and the point.
double visibleFraction(const SceneRaycaster& caster, int object, const ObjectModel& model,
                       const Eigen::Vector3d& eye) {
  const auto& pts = model.top_points;
  if (pts.empty()) return 0.0;
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 200);
  int seen = 0, total = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    const Eigen::Vector3d d = pts[i] - eye;
    const double dist = d.norm();
    ++total;
    const auto hit = caster.cast(eye, d / dist, dist - 0.002);
    if (!hit || hit->object == object) ++seen;
  }
  return static_cast<double>(seen) / static_cast<double>(total);
}

/// factStrings on a generated state.
std::set<std::string> factSet(const std::vector<ObjectModel>& models,
                              const geometry::StateResult& r,
                              const std::vector<ObjectModel>* truth_models) {
  std::set<std::string> facts;
  const auto& s = r.state;
  auto nm = [&](int i) { return models[static_cast<std::size_t>(i)].name; };
  for (const auto& f : s.on) facts.insert("on " + nm(f.top) + " " + nm(f.bottom));
  for (const auto& f : s.block_grasp)
    facts.insert("block_grasp " + nm(f.blocker) + " " + nm(f.blocked));
  for (const auto& f : s.block_push) {
    int dir = f.dir;
    if (truth_models != nullptr) {
      const Eigen::Vector3d v =
          geometry::pushDirection(models[static_cast<std::size_t>(f.pushed)], f.dir);
      double best = -2;
      for (int d = 0; d < symbolic::kNumDirections; ++d) {
        const double c =
            v.dot(geometry::pushDirection((*truth_models)[static_cast<std::size_t>(f.pushed)], d));
        if (c > best) best = c, dir = d;
      }
    }
    facts.insert("block_push " + nm(f.blocker) + " " + nm(f.pushed) + " " + std::to_string(dir));
  }
  return facts;
}

/// Fact agreement over the matched, visible pairs.
void scoreFacts(const PerfectPerceptionResult& truth, const PerceptionResult& seen,
                const std::vector<int>& match, const std::vector<bool>& hidden,
                PerceptionScore* score) {
  std::vector<ObjectModel> t_models, s_models;
  for (std::size_t i = 0; i < truth.models.size(); ++i) {
    if (match[i] < 0 || hidden[i]) continue;
    t_models.push_back(truth.models[i]);
    ObjectModel p = seen.objects[static_cast<std::size_t>(match[i])];
    p.name = t_models.back().name;
    s_models.push_back(std::move(p));
  }
  if (t_models.empty()) return;
  const auto f_truth = factStrings(t_models, truth.table);
  const auto f_seen = factStrings(s_models, seen.table, &t_models);
  std::set<std::string> all = f_truth;
  all.insert(f_seen.begin(), f_seen.end());
  for (const auto& f : all) {
    const bool in_truth = f_truth.count(f) > 0, in_seen = f_seen.count(f) > 0;
    ++score->facts_total;
    if (in_truth && in_seen) {
      ++score->facts_agree;
    } else {
      score->fact_differences.push_back(f + (in_truth ? " (truth only)" : " (perceived only)"));
    }
  }
}

/// Over- and under-segmentation counts (evaluation.hpp). A perceived object is a part of at
/// most one truth object (the one it overlaps most), and a truth object is contained in at most
/// one perceived object: a stray segment where two footprints overlap (a leaning box over its
/// support) counts once.
void scoreSegmentation(const Overlaps& o, const std::vector<int>& match,
                       const std::vector<bool>& hidden, const ScoreOptions& opt,
                       PerceptionScore* score) {
  const std::size_t nt = o.truth_area.size(), ns = o.seen_area.size();
  std::vector<int> seen_to_truth(ns, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    if (match[t] >= 0) seen_to_truth[static_cast<std::size_t>(match[t])] = static_cast<int>(t);
  }
  std::vector<int> parts(nt, 0), contained(ns, 0);
  for (std::size_t s = 0; s < ns; ++s) {  // s is a part of its best t
    int best = -1;
    for (std::size_t t = 0; t < nt; ++t) {
      if (hidden[t] || (seen_to_truth[s] >= 0 && seen_to_truth[s] != static_cast<int>(t))) continue;
      const double i = o.inter[t][s];
      const bool part = i > 0 && i >= opt.part_inside_fraction * o.seen_area[s] &&
                        i >= opt.part_min_fraction * o.truth_area[t];
      if (part && (best < 0 || i > o.inter[static_cast<std::size_t>(best)][s]))
        best = static_cast<int>(t);
    }
    if (best >= 0) ++parts[static_cast<std::size_t>(best)];
  }
  for (std::size_t t = 0; t < nt; ++t) {  // t is contained in its best s
    if (hidden[t]) continue;
    int best = -1;
    for (std::size_t s = 0; s < ns; ++s) {
      if (match[t] >= 0 && match[t] != static_cast<int>(s)) continue;
      const double i = o.inter[t][s];
      const bool inside = i > 0 && i >= opt.part_inside_fraction * o.truth_area[t] &&
                          i >= opt.part_min_fraction * o.seen_area[s];
      if (inside && (best < 0 || i > o.inter[t][static_cast<std::size_t>(best)]))
        best = static_cast<int>(s);
    }
    if (best >= 0) ++contained[static_cast<std::size_t>(best)];
  }
  score->over_segmented =
      static_cast<int>(std::count_if(parts.begin(), parts.end(), [](int n) { return n >= 2; }));
  score->under_segmented = static_cast<int>(
      std::count_if(contained.begin(), contained.end(), [](int n) { return n >= 2; }));
}

}  // namespace

std::set<std::string> factStrings(const std::vector<ObjectModel>& models, const TablePlane& table,
                                  const std::vector<ObjectModel>* directions_of) {
  return factSet(models, geometry::generateState(models, table), directions_of);
}

void ScoreOptions::validate() const {
  auto require = [](bool ok, const std::string& what, double v) {
    if (!ok) throw InvalidArgument("ScoreOptions::" + what + ", got " + std::to_string(v));
  };
  require(match_iou > 0 && match_iou <= 1, "match_iou must be in (0, 1]", match_iou);
  require(part_inside_fraction > 0 && part_inside_fraction <= 1,
          "part_inside_fraction must be in (0, 1]", part_inside_fraction);
  require(part_min_fraction >= 0 && part_min_fraction <= 1, "part_min_fraction must be in [0, 1]",
          part_min_fraction);
  require(min_visible_fraction >= 0 && min_visible_fraction <= 1,
          "min_visible_fraction must be in [0, 1]", min_visible_fraction);
}

double PerceptionScore::precision() const {
  return perceived == 0 ? 1.0 : static_cast<double>(matched) / perceived;
}
double PerceptionScore::recall() const {
  return truth == 0 ? 1.0 : static_cast<double>(matched) / truth;
}
double PerceptionScore::factAgreement() const {
  return facts_total == 0 ? 1.0 : static_cast<double>(facts_agree) / facts_total;
}

PerceptionScore scorePerception(const Scene& truth, const PerceptionResult& seen,
                                const ScoreOptions& options) {
  return scorePerception(truth, perceiveGroundTruth(truth), seen, options);
}

PerceptionScore scorePerception(const Scene& scene, const PerfectPerceptionResult& truth,
                                const PerceptionResult& seen, const ScoreOptions& options) {
  options.validate();
  PerceptionScore score;
  const std::size_t nt = truth.models.size();
  std::vector<bool> hidden(nt, false);
  if (options.camera_xyz) {
    const SceneRaycaster caster(scene);
    for (std::size_t t = 0; t < nt; ++t) {
      hidden[t] = visibleFraction(caster, truth.model_to_scene[t], truth.models[t],
                                  *options.camera_xyz) < options.min_visible_fraction;
    }
  }
  const Overlaps o = overlaps(truth.models, seen.objects);
  const std::vector<int> match = greedyMatch(o, options.match_iou);
  score.truth_to_perceived = match;
  score.truth_hidden = hidden;
  int matched_hidden = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    score.truth_names.push_back(truth.models[t].name);
    double best = 0.0;
    for (std::size_t s = 0; s < seen.objects.size(); ++s) best = std::max(best, o.iou(t, s));
    score.truth_best_iou.push_back(best);
    if (hidden[t]) {
      ++score.hidden;
      matched_hidden += match[t] >= 0;
      continue;
    }
    ++score.truth;
    if (match[t] >= 0) {
      ++score.matched;
      score.iou_sum += o.iou(t, static_cast<std::size_t>(match[t]));
    }
  }
  score.perceived = static_cast<int>(seen.objects.size()) - matched_hidden;
  scoreSegmentation(o, match, hidden, options, &score);
  if (options.facts) scoreFacts(truth, seen, match, hidden, &score);
  return score;
}

bool sameObjects(const PerceptionResult& a, const PerceptionResult& b, double iou) {
  if (a.objects.size() != b.objects.size()) return false;
  const Overlaps o = overlaps(a.objects, b.objects);
  const std::vector<int> match = greedyMatch(o, iou);
  return std::all_of(match.begin(), match.end(), [](int m) { return m >= 0; });
}

// ------------------------------------------------------------------------ the benchmark

void BenchmarkOptions::validate() const {
  if (scenes < 0 || scenes > 100000)
    throw InvalidArgument("BenchmarkOptions::scenes must be in [0, 100000], got " +
                          std::to_string(scenes));
  if (cameras.empty()) throw InvalidArgument("BenchmarkOptions::cameras must not be empty");
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    perceptionBenchmarkCamera(cameras[i]);  // throws for an unknown name
    if (std::find(cameras.begin(), cameras.begin() + static_cast<long>(i), cameras[i]) !=
        cameras.begin() + static_cast<long>(i))
      throw InvalidArgument("BenchmarkOptions::cameras: '" + cameras[i] + "' twice");
  }
  const auto& known = perceptionBenchmarkCategories();
  for (const auto& c : categories) {
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InvalidArgument("BenchmarkOptions::categories: unknown category '" + c +
                            "' (known: " + list + ")");
    }
  }
  if (frames < 1 || frames > 100)
    throw InvalidArgument("BenchmarkOptions::frames must be in [1, 100], got " +
                          std::to_string(frames));
  if (threads < 0 || threads > 256)
    throw InvalidArgument("BenchmarkOptions::threads must be in [0, 256], got " +
                          std::to_string(threads));
  std::error_code ec;
  if (!debug_dir.empty() && !std::filesystem::is_directory(debug_dir, ec))
    throw InvalidArgument("BenchmarkOptions::debug_dir: " + debug_dir + " is no folder");
  perception.validate();
  score.validate();
  noise.validate();
  colour.validate();
}

std::uint32_t frameNoiseSeed(std::uint32_t seed, int scene_index, int camera_index, int frame) {
  return seed * 1000000u + 1000u * static_cast<std::uint32_t>(scene_index) +
         10u * static_cast<std::uint32_t>(camera_index) + static_cast<std::uint32_t>(frame) + 1u;
}

namespace {

void writeDebugView(const std::string& dir, const BenchmarkScene& b,
                    const PerfectPerceptionResult& truth, const PerceptionResult& seen,
                    const BenchmarkFrame& row) {
  const std::string stem = b.scene.name + "_" + row.camera + "_f" + std::to_string(row.frame);
  const auto png = scoreViewPng(truth, seen, row.score, stem);
  const std::filesystem::path folder(dir);
  writeFileAtomically((folder / (stem + ".png")).string(), std::string(png.begin(), png.end()));
  writeFileAtomically((folder / (b.scene.name + ".json")).string(), sceneToJson(b.scene));
}

/// Every camera and frame of one scene; the stability records go to `stability`.
std::vector<BenchmarkFrame> runScene(const BenchmarkScene& b, const BenchmarkOptions& options,
                                     std::vector<BenchmarkStability>* stability) {
  std::vector<BenchmarkFrame> out;
  const PerfectPerceptionResult truth = perceiveGroundTruth(b.scene);
  for (std::size_t c = 0; c < options.cameras.size(); ++c) {
    const BenchmarkCamera& cam = perceptionBenchmarkCamera(options.cameras[c]);
    const CameraIntrinsics k =
        CameraIntrinsics::fromFovy(cam.camera.width, cam.camera.height, cam.camera.fovy_deg);
    ScoreOptions score = options.score;
    score.camera_xyz = cam.camera.xyz;
    std::vector<PerceptionResult> first_two;
    for (int f = 0; f < options.frames; ++f) {
      BenchmarkFrame row;
      row.scene_index = b.index;
      row.scene = b.scene.name;
      row.category = b.category;
      row.camera = cam.name;
      row.frame = f;
      DepthNoiseOptions noise = options.noise;
      noise.seed = frameNoiseSeed(options.seed, b.index, static_cast<int>(c), f);
      row.noise_seed = noise.seed;
      const auto t0 = Clock::now();
      const DepthFrame frame = renderDepth(b.scene, cam.camera, k, noise, options.colour);
      const Cloud cloud = cloudFromDepthFrame(frame);
      row.render_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      PerceptionInput input;
      input.cloud = &cloud;
      input.frame = FrameSource::kCameraPose;
      input.camera_to_scene = frame.camera_to_scene;
      PerceptionResult seen = perceive(input, options.perception);
      row.status = seen.status;
      row.message = seen.message;
      row.perceive_ms = seen.timings.total_ms;
      row.score = scorePerception(b.scene, truth, seen, score);
      const bool wrong =
          row.score.matched < row.score.truth || row.score.matched < row.score.perceived;
      if (!options.debug_dir.empty() && wrong)
        writeDebugView(options.debug_dir, b, truth, seen, row);
      out.push_back(std::move(row));
      if (f < 2) first_two.push_back(std::move(seen));
    }
    if (first_two.size() == 2) {
      BenchmarkStability s;
      s.scene_index = b.index;
      s.camera = cam.name;
      s.objects_first = static_cast<int>(first_two[0].objects.size());
      s.objects_second = static_cast<int>(first_two[1].objects.size());
      s.stable = first_two[0].status == PerceptionStatus::kOk &&
                 first_two[1].status == PerceptionStatus::kOk &&
                 sameObjects(first_two[0], first_two[1], options.score.match_iou);
      stability->push_back(s);
    }
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void fillTotals(BenchmarkResult* result, const BenchmarkOptions& options) {
  for (const auto& camera : options.cameras) {
    std::vector<const BenchmarkFrame*> frames;
    std::vector<const BenchmarkStability*> stab;
    for (const auto& f : result->frames) {
      if (f.camera == camera) frames.push_back(&f);
    }
    for (const auto& s : result->stability) {
      if (s.camera == camera) stab.push_back(&s);
    }
    BenchmarkTotals t = totalsOf(frames, stab);
    t.camera = camera;
    t.category = "all";
    result->per_camera.push_back(t);
    for (const auto& category : perceptionBenchmarkCategories()) {
      std::vector<const BenchmarkFrame*> cf;
      std::set<int> scenes;
      for (const BenchmarkFrame* f : frames) {
        if (f->category != category) continue;
        cf.push_back(f);
        scenes.insert(f->scene_index);
      }
      if (cf.empty()) continue;
      std::vector<const BenchmarkStability*> cs;
      for (const BenchmarkStability* s : stab) {
        if (scenes.count(s->scene_index)) cs.push_back(s);
      }
      BenchmarkTotals ct = totalsOf(cf, cs);
      ct.camera = camera;
      ct.category = category;
      result->per_category.push_back(ct);
    }
  }
}

}  // namespace

BenchmarkTotals totalsOf(const std::vector<const BenchmarkFrame*>& frames,
                         const std::vector<const BenchmarkStability*>& stability) {
  BenchmarkTotals t;
  std::set<int> scenes;
  std::vector<double> ms;
  for (const BenchmarkFrame* f : frames) {
    scenes.insert(f->scene_index);
    ++t.frames;
    t.failed_frames += f->status != PerceptionStatus::kOk;
    const PerceptionScore& s = f->score;
    t.truth += s.truth, t.hidden += s.hidden, t.perceived += s.perceived, t.matched += s.matched;
    t.over_segmented += s.over_segmented, t.under_segmented += s.under_segmented;
    t.facts_total += s.facts_total, t.facts_agree += s.facts_agree;
    t.iou_sum += s.iou_sum;
    ms.push_back(f->perceive_ms);
  }
  for (const BenchmarkStability* s : stability) {
    ++t.stability_checked;
    t.stable += s->stable;
  }
  t.scenes = static_cast<int>(scenes.size());
  t.median_ms = median(ms);
  t.max_ms = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  return t;
}

double BenchmarkTotals::precision() const {
  return perceived == 0 ? 1.0 : static_cast<double>(matched) / perceived;
}
double BenchmarkTotals::recall() const {
  return truth == 0 ? 1.0 : static_cast<double>(matched) / truth;
}
double BenchmarkTotals::factAgreement() const {
  return facts_total == 0 ? 1.0 : static_cast<double>(facts_agree) / facts_total;
}
double BenchmarkTotals::stability() const {
  return stability_checked == 0 ? 1.0 : static_cast<double>(stable) / stability_checked;
}
double BenchmarkTotals::meanIoU() const { return matched == 0 ? 0.0 : iou_sum / matched; }

BenchmarkResult runPerceptionBenchmark(const BenchmarkOptions& options,
                                       const BenchmarkProgress& progress) {
  options.validate();
  const auto t0 = Clock::now();
  std::vector<BenchmarkScene> scenes = perceptionBenchmarkScenes(options.scenes, options.seed);
  if (!options.categories.empty()) {
    scenes.erase(std::remove_if(scenes.begin(), scenes.end(),
                                [&](const BenchmarkScene& b) {
                                  return std::find(options.categories.begin(),
                                                   options.categories.end(),
                                                   b.category) == options.categories.end();
                                }),
                 scenes.end());
  }
  BenchmarkResult result;
  result.threads = resolveThreads(options.threads);
  const std::size_t n = scenes.size();
  std::vector<std::vector<BenchmarkFrame>> frames(n);
  std::vector<std::vector<BenchmarkStability>> stability(n);
  std::mutex progress_mutex;
  int done = 0;
  parallelFor(n, result.threads, [&](std::size_t i) {
    frames[i] = runScene(scenes[i], options, &stability[i]);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(done, static_cast<int>(n), frames[i]);
  });
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& f : frames[i]) result.frames.push_back(std::move(f));
    for (auto& s : stability[i]) result.stability.push_back(s);
  }
  fillTotals(&result, options);
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

// ------------------------------------------------------------------------ real captures

const std::vector<RealCapture>& knownRealCaptures() {
  static const std::vector<RealCapture> captures = {
      {"frame_20121214T142255.814212.pcd",
       "an open laptop (screen up) and a printed cardboard box on a carpet floor", 2},
      {"table_scene_mug_stereo_textured.pcd", "a mug on a textured table (stereo)", 1},
  };
  return captures;
}

std::vector<RealCaptureResult> perceiveRealCaptures(const std::string& folder,
                                                    const PerceptionOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(ExitCode::kFileNotFound, folder + ": no such folder");
  }
  std::vector<RealCaptureResult> out;
  for (const RealCapture& c : knownRealCaptures()) {
    const std::string path = (std::filesystem::path(folder) / c.file).string();
    if (!std::filesystem::exists(path, ec)) continue;
    const Cloud cloud = readCloud(path, options.verbose);
    PerceptionInput input;
    input.cloud = &cloud;
    input.frame = FrameSource::kTable;
    const PerceptionResult r = perceive(input, options);
    RealCaptureResult res;
    res.capture = c;
    res.status = r.status;
    res.message = r.message;
    res.perceived = static_cast<int>(r.objects.size());
    res.right = r.status == PerceptionStatus::kOk && res.perceived == c.objects;
    res.perceive_ms = r.timings.total_ms;
    out.push_back(std::move(res));
  }
  return out;
}

}  // namespace tableclear::perception
