#include "canvas.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace tableclear::report::detail {
namespace {

std::string num(double v) {
  std::string s = fmt::format("{:.1f}", v);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  if (s == "-0") s = "0";
  return s;
}

std::string pointsAttr(const std::vector<Eigen::Vector2d>& pts) {
  std::string out;
  for (const auto& p : pts) {
    if (!out.empty()) out += ' ';
    out += num(p.x()) + "," + num(p.y());
  }
  return out;
}

std::string strokeAttrs(const Item& it) {
  if (!it.stroke) return " stroke=\"none\"";
  std::string s =
      " stroke=\"" + it.stroke->hex() + "\" stroke-width=\"" + num(it.stroke_width) + "\"";
  if (it.dash_px > 0) s += " stroke-dasharray=\"" + num(it.dash_px) + " " + num(it.dash_px) + "\"";
  return s;
}

cv::Scalar bgr(const Colour& c) { return cv::Scalar(c.b, c.g, c.r); }

// Pixel coordinates with 3 fractional bits (cv::LINE_AA draws sub-pixel positions).
constexpr int kShift = 3;
cv::Point fixedPoint(const Eigen::Vector2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * (1 << kShift))),
                   static_cast<int>(std::lround(p.y() * (1 << kShift))));
}

int thickness(double w) { return std::max(1, static_cast<int>(std::lround(w))); }

void strokePolyline(cv::Mat& img, const std::vector<Eigen::Vector2d>& pts, bool closed,
                    const Colour& c, double w, double dash) {
  if (pts.size() < 2) return;
  std::vector<Eigen::Vector2d> path = pts;
  if (closed) path.push_back(pts.front());
  if (dash <= 0) {
    std::vector<cv::Point> poly;
    for (const auto& p : path) poly.push_back(fixedPoint(p));
    cv::polylines(img, poly, false, bgr(c), thickness(w), cv::LINE_AA, kShift);
    return;
  }
  // Dashes: on for `dash` pixels, off for `dash`, continued across segments.
  double phase = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i], b = path[i + 1];
    const double len = (b - a).norm();
    double t = 0.0;
    while (t < len) {
      const double period_pos = std::fmod(phase, 2 * dash);
      const bool on = period_pos < dash;
      const double step = std::min(len - t, on ? dash - period_pos : 2 * dash - period_pos);
      if (on) {
        cv::line(img, fixedPoint(a + (b - a) * (t / len)),
                 fixedPoint(a + (b - a) * ((t + step) / len)), bgr(c), thickness(w), cv::LINE_AA,
                 kShift);
      }
      t += step;
      phase += step;
    }
  }
}

}  // namespace

std::string Colour::hex() const { return fmt::format("#{:02x}{:02x}{:02x}", r, g, b); }

void Canvas::beginGroup(const std::string& id, const std::string& cls) {
  Item it;
  it.kind = Item::Kind::kGroupBegin;
  it.id = id;
  it.cls = cls;
  items_.push_back(std::move(it));
}

void Canvas::endGroup() {
  Item it;
  it.kind = Item::Kind::kGroupEnd;
  items_.push_back(std::move(it));
}

void Canvas::polygon(std::vector<Eigen::Vector2d> pts, std::optional<Colour> fill,
                     std::optional<Colour> stroke, double width, double dash_px) {
  Item it;
  it.kind = Item::Kind::kPolygon;
  it.points = std::move(pts);
  it.fill = fill;
  it.stroke = stroke;
  it.stroke_width = width;
  it.dash_px = dash_px;
  items_.push_back(std::move(it));
}

void Canvas::polyline(std::vector<Eigen::Vector2d> pts, Colour stroke, double width,
                      double dash_px) {
  Item it;
  it.kind = Item::Kind::kPolyline;
  it.points = std::move(pts);
  it.stroke = stroke;
  it.stroke_width = width;
  it.dash_px = dash_px;
  items_.push_back(std::move(it));
}

void Canvas::circle(const Eigen::Vector2d& c, double r, std::optional<Colour> fill,
                    std::optional<Colour> stroke, double width) {
  Item it;
  it.kind = Item::Kind::kCircle;
  it.points = {c};
  it.radius = r;
  it.fill = fill;
  it.stroke = stroke;
  it.stroke_width = width;
  items_.push_back(std::move(it));
}

void Canvas::text(const Eigen::Vector2d& at, const std::string& s, double font_px, Colour colour,
                  bool centred, bool bold, bool halo) {
  Item it;
  it.kind = Item::Kind::kText;
  it.points = {at};
  it.text = s;
  it.font_px = font_px;
  it.fill = colour;
  it.centred = centred;
  it.bold = bold;
  it.halo = halo;
  items_.push_back(std::move(it));
}

void Canvas::arrow(std::vector<Eigen::Vector2d> pts, Colour colour, double width, double dash_px,
                   double head_px) {
  if (pts.size() < 2) return;
  const Eigen::Vector2d tip = pts.back();
  Eigen::Vector2d dir = tip - pts[pts.size() - 2];
  if (dir.norm() < 1e-9) dir = Eigen::Vector2d::UnitX();
  dir.normalize();
  const Eigen::Vector2d normal(-dir.y(), dir.x());
  const Eigen::Vector2d base = tip - head_px * dir;
  // The line stops inside the head so that a thick stroke does not poke through its tip.
  pts.back() = tip - 0.6 * head_px * dir;
  polyline(std::move(pts), colour, width, dash_px);
  polygon({tip, base + 0.45 * head_px * normal, base - 0.45 * head_px * normal}, colour,
          std::nullopt);
}

std::string toSvg(const Canvas& canvas) {
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\">\n",
      canvas.width(), canvas.height(), canvas.width(), canvas.height());
  out += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", canvas.width(),
                     canvas.height());
  for (const Item& it : canvas.items()) {
    switch (it.kind) {
      case Item::Kind::kGroupBegin:
        out += "<g";
        if (!it.id.empty()) out += " id=\"" + xmlEscape(it.id) + "\"";
        if (!it.cls.empty()) out += " class=\"" + xmlEscape(it.cls) + "\"";
        out += ">\n";
        break;
      case Item::Kind::kGroupEnd:
        out += "</g>\n";
        break;
      case Item::Kind::kPolygon:
        out += "<polygon points=\"" + pointsAttr(it.points) + "\" fill=\"" +
               (it.fill ? it.fill->hex() : "none") + "\"" + strokeAttrs(it) +
               " stroke-linejoin=\"round\"/>\n";
        break;
      case Item::Kind::kPolyline:
        out += "<polyline points=\"" + pointsAttr(it.points) + "\" fill=\"none\"" +
               strokeAttrs(it) + " stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
        break;
      case Item::Kind::kCircle:
        out += "<circle cx=\"" + num(it.points[0].x()) + "\" cy=\"" + num(it.points[0].y()) +
               "\" r=\"" + num(it.radius) + "\" fill=\"" + (it.fill ? it.fill->hex() : "none") +
               "\"" + strokeAttrs(it) + "/>\n";
        break;
      case Item::Kind::kText:
        out += "<text x=\"" + num(it.points[0].x()) + "\" y=\"" + num(it.points[0].y()) +
               "\" font-size=\"" + num(it.font_px) + "\" fill=\"" + it.fill->hex() + "\"" +
               (it.centred ? " text-anchor=\"middle\"" : "") +
               (it.bold ? " font-weight=\"bold\"" : "") +
               (it.halo ? " stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\" "
                          "stroke-linejoin=\"round\""
                        : "") +
               ">" + xmlEscape(it.text) + "</text>\n";
        break;
    }
  }
  out += "</svg>\n";
  return out;
}

std::vector<std::uint8_t> toPng(const Canvas& canvas) {
  cv::Mat img(std::max(1, canvas.height()), std::max(1, canvas.width()), CV_8UC3,
              cv::Scalar(255, 255, 255));
  for (const Item& it : canvas.items()) {
    switch (it.kind) {
      case Item::Kind::kGroupBegin:
      case Item::Kind::kGroupEnd:
        break;
      case Item::Kind::kPolygon: {
        if (it.fill && it.points.size() >= 3) {
          std::vector<cv::Point> poly;
          for (const auto& p : it.points) poly.push_back(fixedPoint(p));
          std::vector<std::vector<cv::Point>> polys{poly};
          cv::fillPoly(img, polys, bgr(*it.fill), cv::LINE_AA, kShift);
        }
        if (it.stroke)
          strokePolyline(img, it.points, true, *it.stroke, it.stroke_width, it.dash_px);
        break;
      }
      case Item::Kind::kPolyline:
        strokePolyline(img, it.points, false, *it.stroke, it.stroke_width, it.dash_px);
        break;
      case Item::Kind::kCircle: {
        const int r = static_cast<int>(std::lround(it.radius * (1 << kShift)));
        if (it.fill)
          cv::circle(img, fixedPoint(it.points[0]), r, bgr(*it.fill), cv::FILLED, cv::LINE_AA,
                     kShift);
        if (it.stroke) {
          cv::circle(img, fixedPoint(it.points[0]), r, bgr(*it.stroke), thickness(it.stroke_width),
                     cv::LINE_AA, kShift);
        }
        break;
      }
      case Item::Kind::kText: {
        // Hershey simplex: capitals are about 22 px high at scale 1; SVG's font size is the em.
        const double scale = it.font_px * (it.bold ? 1.1 : 1.0) / 31.0;
        // Hershey strokes two pixels thick look smeared at these sizes: bold is a larger size.
        const int thick = 1;
        int baseline = 0;
        const cv::Size size =
            cv::getTextSize(it.text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &baseline);
        Eigen::Vector2d at = it.points[0];
        if (it.centred) at.x() -= 0.5 * size.width;
        const cv::Point org(static_cast<int>(std::lround(at.x())),
                            static_cast<int>(std::lround(at.y())));
        if (it.halo)
          cv::putText(img, it.text, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255),
                      3, cv::LINE_AA);
        cv::putText(img, it.text, org, cv::FONT_HERSHEY_SIMPLEX, scale, bgr(*it.fill), thick,
                    cv::LINE_AA);
        break;
      }
    }
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 9});
  return png;
}

}  // namespace tableclear::report::detail

namespace tableclear::report {

std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace tableclear::report
