#include "tableclear/report/run_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/core.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "canvas.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"

namespace tableclear::report {

using detail::xmlEscape;

namespace {

const char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<std::uint8_t>& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v =
        (std::uint32_t{in[i]} << 16) | (std::uint32_t{in[i + 1]} << 8) | in[i + 2];
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += kBase64[v & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t{in[i]} << 16;
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = (std::uint32_t{in[i]} << 16) | (std::uint32_t{in[i + 1]} << 8);
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

cv::Scalar objectBgr(std::size_t i) {
  static const std::array<cv::Scalar, 10> palette = {
      cv::Scalar(180, 119, 31),  cv::Scalar(14, 127, 255),  cv::Scalar(44, 160, 44),
      cv::Scalar(40, 39, 214),   cv::Scalar(189, 103, 148), cv::Scalar(75, 86, 140),
      cv::Scalar(194, 119, 227), cv::Scalar(34, 189, 188),  cv::Scalar(207, 190, 23),
      cv::Scalar(127, 127, 127)};
  return palette[i % palette.size()];
}

struct Stage {
  const char* key;
  const char* label;
  const char* colour;
  double (*ms)(const pipeline::StageTimes&);
};
const std::array<Stage, 6> kStages = {{
    {"observe", "observation", "#9e9e9e",
     [](const pipeline::StageTimes& t) { return t.observe_ms; }},
    {"perception", "perception", "#1f77b4",
     [](const pipeline::StageTimes& t) { return t.perception_ms; }},
    {"state", "state", "#ff7f0e", [](const pipeline::StageTimes& t) { return t.state_ms; }},
    {"planning", "planning", "#2ca02c",
     [](const pipeline::StageTimes& t) { return t.planning_ms; }},
    {"reachability", "reachability (IK)", "#d62728",
     [](const pipeline::StageTimes& t) {
       return std::max(0.0, t.reachability_ms - t.motion_planning_ms);
     }},
    {"motion", "path planning", "#8c564b",
     [](const pipeline::StageTimes& t) { return t.motion_planning_ms; }},
}};

/// Stacked bars of the decision stages per iteration (thesis Fig. 7.7), hand-written SVG.
std::string timeChartSvg(const std::vector<IterationSection>& its) {
  const int w = 860, h = 320, left = 60, right = 170, top = 20, bottom = 40;
  const int plot_w = w - left - right, plot_h = h - top - bottom;
  double max_total = 0;
  for (const auto& it : its) {
    double t = 0;
    for (const auto& s : kStages) t += s.ms(it.times);
    max_total = std::max(max_total, t);
  }
  // A round axis maximum: 1, 2 or 5 × 10^k.
  double axis = 1;
  if (max_total > 0) {
    const double p = std::pow(10.0, std::floor(std::log10(max_total)));
    axis = max_total <= p ? p : max_total <= 2 * p ? 2 * p : max_total <= 5 * p ? 5 * p : 10 * p;
  }
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"time-chart\" width=\"{}\" height=\"{}\" "
      "viewBox=\"0 0 {} {}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"11\">\n",
      w, h, w, h);
  out += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", w, h);
  for (int k = 0; k <= 5; ++k) {
    const double v = axis * k / 5.0;
    const double y = top + plot_h - plot_h * k / 5.0;
    out +=
        fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#e0e0e0\"/>\n",
                    left, y, left + plot_w, y);
    out += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>\n", left - 6,
                       y + 4, v);
  }
  out += fmt::format(
      "<text x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">time "
      "(ms)</text>\n",
      top + plot_h / 2, top + plot_h / 2);
  const std::size_t n = std::max<std::size_t>(1, its.size());
  const double slot = static_cast<double>(plot_w) / static_cast<double>(n);
  const double bar = std::max(2.0, std::min(40.0, 0.7 * slot));
  for (std::size_t i = 0; i < its.size(); ++i) {
    const double x = left + slot * (static_cast<double>(i) + 0.5) - bar / 2;
    double base = 0;
    out += fmt::format("<g class=\"bar\" id=\"bar-{}\">\n", its[i].iteration);
    for (const auto& s : kStages) {
      const double v = s.ms(its[i].times);
      const double y0 = top + plot_h - plot_h * base / axis;
      const double y1 = top + plot_h - plot_h * (base + v) / axis;
      out += fmt::format(
          "<rect class=\"stage-{}\" x=\"{:.1f}\" y=\"{:.2f}\" width=\"{:.1f}\" height=\"{:.2f}\" "
          "fill=\"{}\">"
          "<title>iteration {}: {} {:.2f} ms</title></rect>\n",
          s.key, x, y1, bar, std::max(0.0, y0 - y1), s.colour, its[i].iteration, s.label, v);
      base += v;
    }
    out += "</g>\n";
    if (its.size() <= 40 || (i % 5) == 0) {
      out += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                         x + bar / 2, top + plot_h + 16, its[i].iteration);
    }
  }
  out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#333\"/>\n", left,
                     top + plot_h, left + plot_w, top + plot_h);
  out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">iteration</text>\n",
                     left + plot_w / 2, h - 6);
  for (std::size_t k = 0; k < kStages.size(); ++k) {
    const int y = top + 10 + static_cast<int>(k) * 20;
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"14\" height=\"14\" fill=\"{}\"/>",
                       left + plot_w + 16, y - 11, kStages[k].colour);
    out +=
        fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", left + plot_w + 36, y, kStages[k].label);
  }
  out += "</svg>\n";
  return out;
}

std::string outcomeText(const pipeline::IterationRecord& r) {
  if (!r.action) return "nothing executed";
  const auto& o = r.outcome;
  std::string t;
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  if (r.action->kind == symbolic::Action::Kind::kGrasp)
    t += o.grasp_succeeded ? "grasp succeeded" : "GRASP FAILED";
  else if (r.action->kind == symbolic::Action::Kind::kSingulate)
    t += o.completed ? "singulation done" : "singulation not completed";
  else
    t += o.completed ? "push done" : "push not completed";
  if (!o.removed.empty()) t += "; removed " + join(o.removed);
  if (!o.moved.empty()) t += "; moved " + join(o.moved);
  if (!o.fell_off_table.empty()) t += "; FELL OFF THE TABLE: " + join(o.fell_off_table);
  if (!o.progress()) t += "; nothing moved";
  t += fmt::format("; {:.1f} s simulated", o.sim_s);
  if (o.arm.used) {
    t += fmt::format("; arm moved {:.1f} s, tracking within {:.1f} mm, ", o.arm.motion_s,
                     1000.0 * o.arm.max_tcp_error_m);
    t += o.arm.contacts.empty() ? std::string("no unplanned arm contact")
                                : "UNPLANNED ARM CONTACTS: " + join(o.arm.contacts);
    if (!o.moved_untargeted.empty()) t += "; also moved " + join(o.moved_untargeted);
  }
  if (!o.message.empty() && o.message != "done") t += " (" + o.message + ")";
  return t;
}

std::string timesText(const pipeline::StageTimes& t) {
  return fmt::format(
      "observation {:.1f} ms, perception {:.1f} ms, state {:.2f} ms, planning {:.3f} ms, "
      "reachability {:.2f} ms (of which path planning {:.2f} ms) "
      "(decision {:.1f} ms); execution {:.0f} ms wall, {:.1f} s simulated",
      t.observe_ms, t.perception_ms, t.state_ms, t.planning_ms, t.reachability_ms,
      t.motion_planning_ms, t.decisionMs(), t.execution_ms, t.execution_sim_s);
}

const char kStyle[] =
    R"(body{font-family:"DejaVu Sans",Arial,sans-serif;margin:24px;color:#222;max-width:1400px}
h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#f2f2f2}.images{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
figure{margin:0}figcaption{font-size:12px;color:#555}.ok{color:#1a7f37}.bad{color:#b42318}
code{font-size:13px}.iteration{margin-bottom:20px}
)";

// Reports broken images in the console (what the browser check looks for) and marks the page.
const char kScript[] = R"(window.addEventListener('load',function(){var bad=0,imgs=document.images;
for(var i=0;i<imgs.length;i++){if(!imgs[i].complete||imgs[i].naturalWidth===0){bad++;console.error('tableclear report: image did not decode: '+imgs[i].id);}}
document.body.setAttribute('data-images-ok',String(imgs.length-bad));document.body.setAttribute('data-images-bad',String(bad));});
)";

// The parts of RunReport::html(), in the page's order.

// The summary's table of counts and settings (the run finished: setResult() was called).
// `iterations`: the number of iteration sections, for the decision time per iteration.
std::string summaryTable(const pipeline::RunResult& run, const pipeline::RunInfo& info,
                         std::size_t iterations) {
  std::string out;
  auto row = [&](const char* key, const std::string& label, const std::string& value) {
    out += std::string("<tr><th>") + xmlEscape(label) + "</th><td data-key=\"" + key + "\">" +
           xmlEscape(value) + "</td></tr>\n";
  };
  auto names = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? std::string("none") : s;
  };
  out += "<table class=\"summary\">\n";
  row("cleared", "cleared", run.cleared ? "yes" : "no");
  row("stop", "stop", pipeline::stopReasonName(run.stop));
  row("objects_removed", "objects removed", std::to_string(run.removed.size()));
  row("objects_total", "objects in the scene", std::to_string(info.objects_total));
  row("actions", "actions", std::to_string(run.actions));
  row("pushes", "pushes", std::to_string(run.pushes));
  if (run.singulations > 0)
    row("singulations", "singulation pushes", std::to_string(run.singulations));
  if (run.looks_again > 0)
    row("looks_again", "looked again (second view)", std::to_string(run.looks_again));
  row("grasps", "grasps", std::to_string(run.grasps));
  row("failed_grasps", "failed grasps", std::to_string(run.failed_grasps));
  row("backtracks", "backtracks", std::to_string(run.backtracks));
  row("iterations", "iterations", std::to_string(run.iterations));
  row("removed", "removed, in order", names(run.removed));
  row("fell_off_table", "fell off the table", names(run.fell_off_table));
  row("dropped_from_goal", "dropped from the goal", names(run.dropped_from_goal));
  row("setup", "strategy / perception / seed",
      info.strategy + " / " + info.perception + " / " + std::to_string(info.seed));
  const double n = static_cast<double>(std::max<std::size_t>(1, iterations));
  row("decision_per_iteration", "decision per iteration",
      fmt::format("{:.1f} ms", run.times.decisionMs() / n));
  row("execution", "simulated / wall time of execution",
      fmt::format("{:.1f} s / {:.1f} s", run.times.execution_sim_s,
                  run.times.execution_ms / 1000.0));
  out += "</table>\n";
  return out;
}

// The camera at the start and, once there is one, at the end (data URIs; none: nothing).
std::string startAndEndImages(const std::string& initial_camera,
                              const std::string& pending_camera) {
  if (initial_camera.empty()) return "";
  std::string out = "<div class=\"images\">\n";
  out += "<figure><img id=\"camera-start\" class=\"camera\" alt=\"camera at the start\" src=\"" +
         initial_camera + "\"><figcaption>the table at the start (camera)</figcaption></figure>\n";
  if (!pending_camera.empty()) {
    out += "<figure><img id=\"camera-end\" class=\"camera\" alt=\"camera at the end\" src=\"" +
           pending_camera + "\"><figcaption>the table at the end (camera)</figcaption></figure>\n";
  }
  out += "</div>\n";
  return out;
}

// The first iteration's plan beside the actions executed, step by step.
std::string plansSection(const std::vector<std::string>& initial_plan,
                         const std::vector<std::string>& executed) {
  std::string out = "<section id=\"plans\">\n<h2>Initial plan vs executed actions</h2>\n";
  out +=
      "<table class=\"plans\">\n<tr><th>step</th><th>initial plan (iteration "
      "1)</th><th>executed</th></tr>\n";
  const std::size_t rows = std::max(initial_plan.size(), executed.size());
  for (std::size_t k = 0; k < rows; ++k) {
    out += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>\n", k + 1,
                       k < initial_plan.size() ? xmlEscape(initial_plan[k]) : "",
                       k < executed.size() ? xmlEscape(executed[k]) : "");
  }
  out += "</table>\n</section>\n";
  return out;
}

// One iteration: its images (camera, arm during the action, segmentation, state) and its text.
std::string iterationSection(const IterationSection& sec) {
  std::string out =
      fmt::format("<section id=\"iteration-{}\" class=\"iteration\">\n<h2>Iteration {}</h2>\n",
                  sec.iteration, sec.iteration);
  out += "<div class=\"images\">\n";
  if (!sec.camera_data_uri.empty()) {
    out += fmt::format(
        "<figure><img id=\"camera-{}\" class=\"camera\" alt=\"camera\" "
        "src=\"{}\"><figcaption>camera "
        "before the observation</figcaption></figure>\n",
        sec.iteration, sec.camera_data_uri);
  }
  if (!sec.action_data_uri.empty()) {
    out += fmt::format(
        "<figure><img id=\"action-{}\" class=\"camera\" alt=\"the arm during the action\" "
        "src=\"{}\"><figcaption>the arm during the action (at the object)</figcaption>"
        "</figure>\n",
        sec.iteration, sec.action_data_uri);
  }
  out += fmt::format(
      "<figure><img id=\"segmentation-{}\" class=\"segmentation\" alt=\"perceived objects\" "
      "src=\"{}\"><figcaption>perceived objects (top points per object)</figcaption></figure>\n",
      sec.iteration, sec.segmentation_data_uri);
  if (!sec.state_svg.empty()) {
    out += "<figure class=\"state\">" + sec.state_svg +
           "<figcaption>state: facts, pushes, grasps, the action "
           "chosen</figcaption></figure>\n";
  }
  out += "</div>\n" + sec.html + "</section>\n";
  return out;
}

}  // namespace

void RunReportOptions::validate() const {
  if (camera_max_width_px < 16)
    throw InvalidArgument("RunReportOptions: camera_max_width_px must be >= 16");
  if (jpeg_quality < 1 || jpeg_quality > 100)
    throw InvalidArgument("RunReportOptions: jpeg_quality must be 1..100");
  if (segmentation_side_px < 64)
    throw InvalidArgument("RunReportOptions: segmentation_side_px must be >= 64");
  state_view.validate();
  state.validate();
}

std::string dataUri(const std::string& mime, const std::vector<std::uint8_t>& bytes) {
  return "data:" + mime + ";base64," + base64(bytes);
}

std::vector<std::uint8_t> encodeRgb(const sim::RgbImage& image, int max_width, bool jpeg,
                                    int jpeg_quality) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() !=
          3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw InvalidArgument(fmt::format("encodeRgb: a {}x{} image with {} bytes", image.width,
                                      image.height, image.rgb.size()));
  }
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (max_width > 0 && image.width > max_width) {
    const int h = std::max(
        1,
        static_cast<int>(std::lround(image.height * static_cast<double>(max_width) / image.width)));
    cv::Mat small;
    cv::resize(bgr, small, cv::Size(max_width, h), 0, 0, cv::INTER_AREA);
    bgr = small;
  }
  std::vector<std::uint8_t> out;
  if (jpeg) {
    cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, std::clamp(jpeg_quality, 1, 100)});
  } else {
    cv::imencode(".png", bgr, out, {cv::IMWRITE_PNG_COMPRESSION, 9});
  }
  return out;
}

std::vector<std::uint8_t> renderObjectsPng(const std::vector<ObjectModel>& objects,
                                           const std::vector<Eigen::Vector2d>& table_outline,
                                           int side_px) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& m : objects) {
    for (const auto& p : m.footprint) grow(p.x(), p.y());
    for (const auto& p : m.top_points) grow(p.x(), p.y());
  }
  if (!(x1 > x0 && y1 > y0)) {
    for (const auto& p : table_outline) grow(p.x(), p.y());
  }
  if (!(x1 > x0 && y1 > y0)) x0 = 0.3, x1 = 0.9, y0 = -0.3, y1 = 0.3;
  const double margin = 0.04;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const double scale = side_px / std::max(x1 - x0, y1 - y0);
  const int rows = std::max(1, static_cast<int>(std::ceil((x1 - x0) * scale)));
  const int cols = std::max(1, static_cast<int>(std::ceil((y1 - y0) * scale)));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((y1 - y) * scale)),
                     static_cast<int>(std::lround((x1 - x) * scale)));
  };
  cv::Mat img(rows, cols, CV_8UC3, cv::Scalar(255, 255, 255));
  if (table_outline.size() >= 3) {
    std::vector<cv::Point> poly;
    for (const auto& p : table_outline) poly.push_back(px(p.x(), p.y()));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(214, 230, 238));
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (const auto& p : objects[i].top_points) {
      const cv::Point q = px(p.x(), p.y());
      if (q.x >= 0 && q.y >= 0 && q.x < cols && q.y < rows)
        img.at<cv::Vec3b>(q) =
            cv::Vec3b(static_cast<uchar>(objectBgr(i)[0]), static_cast<uchar>(objectBgr(i)[1]),
                      static_cast<uchar>(objectBgr(i)[2]));
    }
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& m = objects[i];
    std::vector<cv::Point> outline;
    for (const auto& p : m.footprint) outline.push_back(px(p.x(), p.y()));
    if (outline.size() >= 2) cv::polylines(img, outline, true, objectBgr(i), 1, cv::LINE_AA);
  }
  for (const auto& m : objects) {
    int base = 0;
    const cv::Size ts = cv::getTextSize(m.name, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base);
    const cv::Point c =
        px(m.centroid.x(), m.centroid.y()) - cv::Point(ts.width / 2, -ts.height / 2);
    cv::putText(img, m.name, c, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 3,
                cv::LINE_AA);
    cv::putText(img, m.name, c, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 9});
  return png;
}

RunReport::RunReport(const Scene& scene, RunReportOptions options)
    : scene_(scene), options_(std::move(options)) {
  options_.validate();
}

void RunReport::addCameraImage(const sim::RgbImage& image) {
  const auto bytes =
      encodeRgb(image, options_.camera_max_width_px, options_.camera_jpeg, options_.jpeg_quality);
  pending_camera_ = dataUri(options_.camera_jpeg ? "image/jpeg" : "image/png", bytes);
  if (initial_camera_.empty()) initial_camera_ = pending_camera_;
}

void RunReport::addActionImage(const sim::RgbImage& image) {
  if (sections_.empty()) return;
  const auto bytes =
      encodeRgb(image, options_.camera_max_width_px, options_.camera_jpeg, options_.jpeg_quality);
  sections_.back().action_data_uri =
      dataUri(options_.camera_jpeg ? "image/jpeg" : "image/png", bytes);
}

namespace {

/// What an iteration's state picture draws: the loop's own grasps, pushes and singulations (its
/// candidate grasp, its low pushes: what it executed) with its facts; regenerated from the
/// objects, at the record's rung, only for a record that does not carry them.
geometry::StateResult drawnState(const pipeline::IterationRecord& r, const TablePlane& table,
                                 const geometry::StateOptions& base) {
  geometry::StateResult drawn;
  if (r.geometry.size() == r.objects.size()) {
    drawn.objects = r.geometry;
    drawn.state = r.state;
    return drawn;
  }
  geometry::StateOptions so = base;
  so.grasp_clearance_m = r.grasp_clearance_m;
  so.path_blocks_push = r.path_blocks_push;
  so.gripper_path_blocks_push = r.gripper_path_blocks_push;
  return geometry::generateState(r.objects, table, so);
}

}  // namespace

void RunReport::addIteration(const pipeline::IterationRecord& r) {
  IterationSection sec;
  sec.iteration = r.iteration;
  sec.camera_data_uri = std::move(pending_camera_);
  pending_camera_.clear();
  sec.times = r.times;

  // The table as the loop's state generation saw it: the scene's rectangle on z = 0.
  TablePlane table;
  const Eigen::Vector2d c = scene_.table.center, h = 0.5 * scene_.table.size;
  table.outline = {{c.x() - h.x(), c.y() - h.y(), 0},
                   {c.x() + h.x(), c.y() - h.y(), 0},
                   {c.x() + h.x(), c.y() + h.y(), 0},
                   {c.x() - h.x(), c.y() + h.y(), 0}};
  std::vector<Eigen::Vector2d> outline2;
  for (const auto& p : table.outline) outline2.emplace_back(p.x(), p.y());
  sec.segmentation_data_uri =
      dataUri("image/png", renderObjectsPng(r.objects, outline2, options_.segmentation_side_px));

  const symbolic::State& s = r.state;
  std::string body;
  if (static_cast<int>(r.objects.size()) == s.numObjects()) {
    StateView view =
        stateView(r.objects, table, drawnState(r, table, options_.state), options_.state.gripper);
    view.state = s;  // the loop's facts, ik flags and goal
    view.plan = r.plan.plan;
    if (r.plan.plan.empty())
      view.plan_note = r.plan.status == symbolic::PlanStatus::kSolved
                           ? "nothing to do"
                           : symbolic::planStatusName(r.plan.status);
    view.title =
        fmt::format("iteration {}: {} objects, rung {}", r.iteration, r.objects.size(), r.rung);
    TopViewOptions vo = options_.state_view;
    vo.id_prefix = fmt::format("it{}-", r.iteration);
    sec.state_svg = renderSvg(view, vo);
  }

  body += fmt::format(
      "<p>observation: {} depth points, perception <code>{}</code>; {} objects; rung {} (grasp "
      "clearance {:.3f} m{}{})</p>\n",
      r.observed_points, perceptionStatusName(r.perception_status), r.objects.size(), r.rung,
      r.grasp_clearance_m, r.path_blocks_push ? "" : ", pushes may shove others",
      r.gripper_path_blocks_push ? ", gripper path blocks pushes" : "");
  if (r.look_again.taken) {
    body += fmt::format(
        "<p class=\"look-again\">looked again: {} of {} objects wider than the gripper opens in "
        "the first view; the second view ({} depth points) fused with it gives {} objects, {} "
        "that wide ({:.0f} ms)</p>\n",
        r.look_again.ambiguous_before, r.look_again.objects_before, r.look_again.points,
        r.look_again.objects_after, r.look_again.ambiguous_after, r.look_again.ms);
  }
  body += fmt::format("<p>facts: {} on, {} block_grasp, {} block_push</p>\n", s.on.size(),
                      s.block_grasp.size(), s.block_push.size());
  std::string plan_text;
  for (const auto& a : r.plan.plan)
    plan_text += (plan_text.empty() ? "" : " ") + symbolic::toString(a, s);
  body += fmt::format(
      "<p class=\"plan\">plan ({}, {} actions, cost {}, {} states expanded): <code>{}</code></p>\n",
      symbolic::planStatusName(r.plan.status), r.plan.plan.size(), r.plan.cost, r.plan.expanded,
      xmlEscape(plan_text.empty() ? "(empty)" : plan_text));
  if (!r.backtracks.empty()) {
    body += "<p>backtracks:</p><ul class=\"backtracks\">\n";
    for (const auto& b : r.backtracks) {
      body += "<li><code>" + xmlEscape(symbolic::toString(b.action, s)) +
              "</code>: " + xmlEscape(b.reason) + "</li>\n";
    }
    body += "</ul>\n";
  } else {
    body += "<p>backtracks: none</p>\n";
  }
  if (!r.dropped_from_goal.empty()) {
    std::string names;
    for (const auto& n : r.dropped_from_goal) names += (names.empty() ? "" : ", ") + n;
    body += "<p>dropped from the goal: " + xmlEscape(names) + "</p>\n";
  }
  const std::string outcome = outcomeText(r);
  const bool good =
      r.action && (r.action->kind == symbolic::Action::Kind::kGrasp ? r.outcome.grasp_succeeded
                                                                    : r.outcome.completed);
  body += fmt::format(
      "<p class=\"action\">action: <code>{}</code> &rarr; <span class=\"{}\">{}</span></p>\n",
      xmlEscape(r.action ? r.action_text : std::string("(nothing to do)")), good ? "ok" : "bad",
      xmlEscape(outcome));
  body += "<p class=\"times\">" + xmlEscape(timesText(r.times)) + "</p>\n";
  sec.html = std::move(body);

  if (sections_.empty()) {
    for (const auto& a : r.plan.plan) initial_plan_.push_back(symbolic::toString(a, s));
  }
  executed_.push_back(r.action ? r.action_text + " → " + outcome : std::string("(nothing to do)"));
  sections_.push_back(std::move(sec));
}

void RunReport::setResult(const pipeline::RunResult& run, const pipeline::RunInfo& info) {
  run_ = run;
  run_.records.clear();
  info_ = info;
  have_result_ = true;
}

std::string RunReport::html() const {
  std::string out;
  const std::string scene_name = info_.scene.empty() ? scene_.name : info_.scene;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<title>tableclear run: " + xmlEscape(scene_name) + "</title>\n<style>" + kStyle +
         "</style>\n</head>\n<body>\n";
  out += "<h1>tableclear run &mdash; scene '" + xmlEscape(scene_name) + "'</h1>\n";

  out += "<section id=\"summary\">\n<h2>Summary</h2>\n";
  out += have_result_ ? summaryTable(run_, info_, sections_.size())
                      : std::string("<p>(the run did not finish)</p>\n");
  out += startAndEndImages(initial_camera_, pending_camera_);
  out += "</section>\n";

  out += plansSection(initial_plan_, executed_);

  // Stage times.
  out += "<section id=\"timings\">\n<h2>Time per stage and iteration</h2>\n";
  out +=
      "<p>Decision stages per iteration, stacked (as thesis Fig. 7.7). The execution of the action "
      "(simulation) "
      "is not part of the decision and is listed below each iteration.</p>\n";
  out += timeChartSvg(sections_);
  out += "</section>\n";

  for (const auto& sec : sections_) out += iterationSection(sec);
  out += std::string("<script>") + kScript + "</script>\n</body>\n</html>\n";
  return out;
}

void RunReport::writeHtml(const std::string& path) const { writeFileAtomically(path, html()); }

}  // namespace tableclear::report
