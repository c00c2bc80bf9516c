// The top-down picture of a segmentation (OpenCV drawing and PNG encoding).

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tableclear/perception/perceive.hpp"

namespace tableclear::perception {
namespace {

/// Distinct colours (BGR) for objects, repeating after 10.
cv::Scalar objectColour(int i) {
  static const std::array<cv::Scalar, 10> palette = {
      cv::Scalar(49, 130, 230), cv::Scalar(60, 180, 75),  cv::Scalar(200, 70, 40),
      cv::Scalar(25, 225, 255), cv::Scalar(180, 30, 145), cv::Scalar(240, 240, 70),
      cv::Scalar(230, 50, 240), cv::Scalar(60, 245, 210), cv::Scalar(75, 25, 230),
      cv::Scalar(128, 128, 0)};
  return palette[static_cast<std::size_t>(i) % palette.size()];
}

}  // namespace

std::vector<std::uint8_t> renderTopViewPng(const PerceptionResult& result, double pixels_per_m) {
  // Bounds: the table outline and every table or object point.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& p : result.table.outline) grow(p.x(), p.y());
  for (std::size_t i = 0; i < result.labelled_points.size(); ++i) {
    if (result.labels[i] != kLabelNone)
      grow(result.labelled_points[i].x(), result.labelled_points[i].y());
  }
  if (!(x1 > x0) || !(y1 > y0)) x0 = -0.5, x1 = 0.5, y0 = -0.5, y1 = 0.5;
  const double margin = 0.02;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  // Keep the picture at most 2000 pixels a side.
  const double scale = std::min(pixels_per_m, 2000.0 / std::max(x1 - x0, y1 - y0));
  const int rows = std::max(1, static_cast<int>(std::ceil((x1 - x0) * scale)));
  const int cols = std::max(1, static_cast<int>(std::ceil((y1 - y0) * scale)));
  // Seen from above with the robot at the bottom: scene +x up the picture, +y to the left.
  auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((y1 - y) * scale)),
                     static_cast<int>(std::lround((x1 - x) * scale)));
  };
  cv::Mat image(rows, cols, CV_8UC3, cv::Scalar(255, 255, 255));
  if (result.table.outline.size() >= 3) {
    std::vector<cv::Point> hull;
    for (const auto& p : result.table.outline) hull.push_back(pixel(p.x(), p.y()));
    cv::fillConvexPoly(image, hull, cv::Scalar(215, 215, 215));
  }
  for (std::size_t i = 0; i < result.labelled_points.size(); ++i) {
    const int label = result.labels[i];
    if (label < kLabelFirstObject) continue;
    const auto& p = result.labelled_points[i];
    const cv::Point px = pixel(p.x(), p.y());
    if (px.x >= 0 && px.y >= 0 && px.x < cols && px.y < rows) {
      cv::circle(image, px, 1, objectColour(label - kLabelFirstObject), cv::FILLED);
    }
  }
  for (std::size_t k = 0; k < result.objects.size(); ++k) {
    const auto& m = result.objects[k];
    std::vector<cv::Point> outline;
    for (const auto& p : m.footprint) outline.push_back(pixel(p.x(), p.y()));
    if (outline.size() >= 2)
      cv::polylines(image, outline, true, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    const cv::Point c = pixel(m.centroid.x(), m.centroid.y());
    cv::putText(image, m.name, c, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", image, png);
  return png;
}

}  // namespace tableclear::perception
