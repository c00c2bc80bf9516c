// The perception benchmark's files: results.csv, results.md, summary.json, and the terminal's
// headline table (evaluation.hpp).

#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "tableclear/perception/evaluation.hpp"

namespace tableclear::perception {
namespace {

const char* metOrMissed(bool met) { return met ? "met" : "**missed**"; }

std::string percent(double x) { return fmt::format("{:.1f} %", 100.0 * x); }

bool targetsMet(const BenchmarkTotals& t) {
  return t.precision() >= kPrecisionTarget && t.recall() >= kRecallTarget;
}

/// One markdown table of totals; `label` names the first column (camera or category).
std::string totalsTable(const std::vector<const BenchmarkTotals*>& rows, bool by_category) {
  std::string md = fmt::format(
      "| {} | scenes | frames | truth | hidden | perceived | matched | precision | recall | "
      "over | under | mean IoU | facts agree | stable | median ms | max ms |{}\n",
      by_category ? "category" : "camera", by_category ? "" : " targets (P, R ≥ 0.95) |");
  md += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|";
  md += by_category ? "\n" : "---|\n";
  for (const BenchmarkTotals* t : rows) {
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {:.3f} | {:.3f} | {} | {} | {:.3f} | {} | {}/{} | "
        "{:.0f} | {:.0f} |",
        by_category ? t->category : t->camera, t->scenes, t->frames, t->truth, t->hidden,
        t->perceived, t->matched, t->precision(), t->recall(), t->over_segmented,
        t->under_segmented, t->meanIoU(), percent(t->factAgreement()), t->stable,
        t->stability_checked, t->median_ms, t->max_ms);
    if (!by_category) {
      md +=
          fmt::format(" precision {}, recall {} |", metOrMissed(t->precision() >= kPrecisionTarget),
                      metOrMissed(t->recall() >= kRecallTarget));
    }
    md += "\n";
  }
  return md;
}

nlohmann::json totalsJson(const BenchmarkTotals& t) {
  return {{"camera", t.camera},
          {"category", t.category},
          {"scenes", t.scenes},
          {"frames", t.frames},
          {"failed_frames", t.failed_frames},
          {"truth", t.truth},
          {"hidden", t.hidden},
          {"perceived", t.perceived},
          {"matched", t.matched},
          {"precision", t.precision()},
          {"recall", t.recall()},
          {"over_segmented", t.over_segmented},
          {"under_segmented", t.under_segmented},
          {"mean_iou", t.meanIoU()},
          {"facts_total", t.facts_total},
          {"facts_agree", t.facts_agree},
          {"fact_agreement", t.factAgreement()},
          {"stable", t.stable},
          {"stability_checked", t.stability_checked},
          {"stability", t.stability()},
          {"median_perceive_ms", t.median_ms},
          {"max_perceive_ms", t.max_ms}};
}

/// Frames that missed or invented objects, worst first (at most `limit`).
std::string missTable(const BenchmarkResult& result, std::size_t limit) {
  std::vector<const BenchmarkFrame*> bad;
  for (const auto& f : result.frames) {
    if (f.score.matched < f.score.truth || f.score.matched < f.score.perceived) bad.push_back(&f);
  }
  std::stable_sort(bad.begin(), bad.end(), [](const BenchmarkFrame* a, const BenchmarkFrame* b) {
    const int ea = (a->score.truth - a->score.matched) + (a->score.perceived - a->score.matched);
    const int eb = (b->score.truth - b->score.matched) + (b->score.perceived - b->score.matched);
    return ea > eb;
  });
  std::string md =
      fmt::format("{} of {} frames missed or added objects", bad.size(), result.frames.size());
  if (bad.empty()) return md + ".\n";
  md += bad.size() > limit ? fmt::format("; the {} worst:\n\n", limit) : ":\n\n";
  md +=
      "| scene | camera | frame | truth | perceived | matched | over | under | missed (best IoU) "
      "|\n";
  md += "|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (std::size_t i = 0; i < bad.size() && i < limit; ++i) {
    const BenchmarkFrame& f = *bad[i];
    std::string missed;
    for (std::size_t t = 0; t < f.score.truth_names.size(); ++t) {
      if (f.score.truth_to_perceived[t] >= 0 || f.score.truth_hidden[t]) continue;
      missed += fmt::format("{}{} ({:.2f})", missed.empty() ? "" : ", ", f.score.truth_names[t],
                            f.score.truth_best_iou[t]);
    }
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", f.scene, f.camera,
                      f.frame, f.score.truth, f.score.perceived, f.score.matched,
                      f.score.over_segmented, f.score.under_segmented, missed);
  }
  return md;
}

}  // namespace

std::string benchmarkCsv(const BenchmarkResult& result) {
  std::string csv =
      "scene_index,scene,category,camera,frame,noise_seed,status,truth,hidden,perceived,matched,"
      "over_segmented,under_segmented,facts_total,facts_agree,mean_iou,perceive_ms,render_ms\n";
  for (const auto& f : result.frames) {
    const PerceptionScore& s = f.score;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.4f},{:.2f},{:.2f}\n",
                       f.scene_index, f.scene, f.category, f.camera, f.frame, f.noise_seed,
                       perceptionStatusName(f.status), s.truth, s.hidden, s.perceived, s.matched,
                       s.over_segmented, s.under_segmented, s.facts_total, s.facts_agree,
                       s.matched ? s.iou_sum / s.matched : 0.0, f.perceive_ms, f.render_ms);
  }
  return csv;
}

std::string benchmarkMarkdown(const BenchmarkResult& result,
                              const std::vector<RealCaptureResult>& real,
                              const BenchmarkReportInfo& info) {
  std::string md = "# Perception benchmark\n\n";
  md += fmt::format("Command: `{}`  \nMachine: {}; {} worker threads; wall time {:.1f} s.\n\n",
                    info.command, info.machine, result.threads, result.wall_s);
  md +=
      "Objects matched one-to-one at footprint IoU ≥ 0.5; over = truth objects split over ≥ 2 "
      "perceived ones, under = perceived objects spanning ≥ 2 truth ones; hidden = truth objects "
      "less than half of whose top the camera sees (left out); facts agree = on / block_grasp / "
      "block_push true on both sides over those true on either; stable = scenes whose two "
      "frames (two noise seeds) give the same objects.\n\n## Per camera pose\n\n";
  std::vector<const BenchmarkTotals*> rows;
  for (const auto& t : result.per_camera) rows.push_back(&t);
  md += totalsTable(rows, false);
  for (const auto& cam : result.per_camera) {
    md += fmt::format("\n## {} by category\n\n", cam.camera);
    std::vector<const BenchmarkTotals*> cats;
    for (const auto& t : result.per_category) {
      if (t.camera == cam.camera) cats.push_back(&t);
    }
    md += totalsTable(cats, true);
  }
  if (!real.empty()) {
    md +=
        "\n## Real captures (FrameSource::kTable)\n\n| file | on it | expected | perceived | "
        "right | ms |\n|---|---|---:|---:|---|---:|\n";
    for (const auto& r : real) {
      md += fmt::format("| {} | {} | {} | {} | {} | {:.0f} |\n", r.capture.file,
                        r.capture.description, r.capture.objects, r.perceived,
                        r.right ? "yes" : "**no**", r.perceive_ms);
    }
  }
  md += "\n## Frames with errors\n\n" + missTable(result, 40);
  return md;
}

std::string benchmarkSummaryJson(const BenchmarkResult& result,
                                 const std::vector<RealCaptureResult>& real,
                                 const BenchmarkReportInfo& info) {
  nlohmann::json doc;
  doc["format"] = "tableclear-perception-bench/1";
  doc["command"] = info.command;
  doc["machine"] = info.machine;
  doc["threads"] = result.threads;
  doc["wall_s"] = result.wall_s;
  doc["targets"] = {{"precision", kPrecisionTarget}, {"recall", kRecallTarget}};
  bool all_met = true;
  doc["per_camera"] = nlohmann::json::array();
  for (const auto& t : result.per_camera) {
    nlohmann::json j = totalsJson(t);
    j["targets_met"] = targetsMet(t);
    all_met = all_met && targetsMet(t);
    doc["per_camera"].push_back(j);
  }
  doc["per_category"] = nlohmann::json::array();
  for (const auto& t : result.per_category) doc["per_category"].push_back(totalsJson(t));
  doc["real_captures"] = nlohmann::json::array();
  for (const auto& r : real) {
    doc["real_captures"].push_back({{"file", r.capture.file},
                                    {"expected", r.capture.objects},
                                    {"perceived", r.perceived},
                                    {"status", perceptionStatusName(r.status)},
                                    {"right", r.right},
                                    {"perceive_ms", r.perceive_ms}});
    all_met = all_met && r.right;
  }
  doc["targets_met"] = all_met;
  return doc.dump(2) + "\n";
}

std::string benchmarkHeadline(const BenchmarkResult& result) {
  std::string out = fmt::format("{:<12} {:>6} {:>9} {:>7} {:>5} {:>5} {:>7} {:>8} {:>7} {:>7}\n",
                                "camera", "scenes", "precision", "recall", "over", "under", "facts",
                                "stable", "med ms", "max ms");
  for (const auto& t : result.per_camera) {
    out += fmt::format(
        "{:<12} {:>6} {:>9.3f} {:>7.3f} {:>5} {:>5} {:>6.1f}% {:>8} {:>7.0f} {:>7.0f}  {}\n",
        t.camera, t.scenes, t.precision(), t.recall(), t.over_segmented, t.under_segmented,
        100.0 * t.factAgreement(), fmt::format("{}/{}", t.stable, t.stability_checked), t.median_ms,
        t.max_ms, targetsMet(t) ? "targets met" : "targets missed");
  }
  return out;
}

}  // namespace tableclear::perception
