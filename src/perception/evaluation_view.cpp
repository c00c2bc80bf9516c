// A top-down picture of one scored frame (evaluation.hpp, scoreViewPng): for looking at what
// the benchmark counted as a miss.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tableclear/perception/evaluation.hpp"

namespace tableclear::perception {
namespace {

cv::Scalar segmentColour(int k) {
  return cv::Scalar(60 + (k * 97) % 160, 60 + (k * 53 + 120) % 160, 60 + (k * 151 + 40) % 160);
}

}  // namespace

std::vector<std::uint8_t> scoreViewPng(const PerfectPerceptionResult& truth,
                                       const PerceptionResult& seen, const PerceptionScore& score,
                                       const std::string& title) {
  // The benchmark's region with a margin: x 0.35–0.9, y ±0.3, 1 px per mm; scene +x up the
  // picture, +y to the left (the robot at the bottom), as renderTopViewPng.
  const double x0 = 0.35, x1 = 0.90, y0 = -0.30, y1 = 0.30, scale = 1000.0;
  const int rows = static_cast<int>((x1 - x0) * scale), cols = static_cast<int>((y1 - y0) * scale);
  auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((y1 - y) * scale)),
                     static_cast<int>(std::lround((x1 - x) * scale)));
  };
  cv::Mat image(rows + 50, cols, CV_8UC3, cv::Scalar(235, 235, 235));
  for (std::size_t i = 0; i < seen.labelled_points.size(); ++i) {
    const int label = seen.labels[i];
    if (label < kLabelFirstObject) continue;
    const auto& p = seen.labelled_points[i];
    const cv::Point px = pixel(p.x(), p.y());
    if (px.x >= 0 && px.y >= 0 && px.x < cols && px.y < rows)
      cv::circle(image, px, 1, segmentColour(label - kLabelFirstObject), cv::FILLED);
  }
  auto outline = [&](const std::vector<Eigen::Vector3d>& footprint) {
    std::vector<cv::Point> out;
    for (const auto& p : footprint) out.push_back(pixel(p.x(), p.y()));
    return out;
  };
  // Perceived footprints thin, in their segment's colour; truth thick: green matched, red missed,
  // grey hidden.
  for (std::size_t k = 0; k < seen.objects.size(); ++k) {
    const auto o = outline(seen.objects[k].footprint);
    if (o.size() >= 2) cv::polylines(image, o, true, segmentColour(static_cast<int>(k)), 1);
  }
  for (std::size_t t = 0; t < truth.models.size(); ++t) {
    const bool hidden = t < score.truth_hidden.size() && score.truth_hidden[t];
    const bool matched = t < score.truth_to_perceived.size() && score.truth_to_perceived[t] >= 0;
    const cv::Scalar colour = hidden    ? cv::Scalar(150, 150, 150)
                              : matched ? cv::Scalar(40, 160, 40)
                                        : cv::Scalar(40, 40, 220);
    const auto o = outline(truth.models[t].footprint);
    if (o.size() >= 2) cv::polylines(image, o, true, colour, 2, cv::LINE_AA);
    const Eigen::Vector3d& c = truth.models[t].centroid;
    const std::string label =
        t < score.truth_best_iou.size()
            ? fmt::format("{} {:.2f}", truth.models[t].name, score.truth_best_iou[t])
            : truth.models[t].name;
    cv::putText(image, label, pixel(c.x(), c.y()), cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1,
                cv::LINE_AA);
  }
  const std::string counts = fmt::format(
      "truth {} (hidden {}), perceived {}, matched {}, over {}, under {}", score.truth,
      score.hidden, score.perceived, score.matched, score.over_segmented, score.under_segmented);
  for (const auto& [text, row] :
       {std::pair<const std::string*, int>{&title, rows + 20}, {&counts, rows + 42}}) {
    cv::putText(image, *text, cv::Point(8, row), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", image, png);
  return png;
}

}  // namespace tableclear::perception
