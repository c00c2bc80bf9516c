#pragma once
// A small display list in picture pixels that is written out two ways: as SVG text and as a
// PNG rasterised with OpenCV — so the SVG and the PNG of a view show the same drawing.
// Internal to the report module (OpenCV stays in canvas.cpp).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "report/xml.hpp"

namespace tableclear::report::detail {

struct Colour {
  std::uint8_t r = 0, g = 0, b = 0;
  std::string hex() const;  ///< "#rrggbb"
};

struct Item {
  enum class Kind { kGroupBegin, kGroupEnd, kPolygon, kPolyline, kText, kCircle };
  Kind kind = Kind::kPolygon;
  std::vector<Eigen::Vector2d> points;  ///< pixels (x right, y down); text/circle: points[0]
  std::optional<Colour> fill;
  std::optional<Colour> stroke;
  double stroke_width = 1.0;
  double dash_px = 0.0;  ///< dash length (gaps as long); 0 = solid
  double radius = 0.0;   ///< circle
  std::string text;
  double font_px = 12.0;
  bool centred = false;  ///< text anchored at its middle (else at its start)
  bool bold = false;
  bool halo = false;    ///< text drawn over a white outline, legible on anything
  std::string id, cls;  ///< groups only
};

class Canvas {
 public:
  Canvas(int width, int height) : width_(width), height_(height) {}
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<Item>& items() const { return items_; }

  void beginGroup(const std::string& id, const std::string& cls);
  void endGroup();
  void polygon(std::vector<Eigen::Vector2d> pts, std::optional<Colour> fill,
               std::optional<Colour> stroke, double width = 1.0, double dash_px = 0.0);
  void polyline(std::vector<Eigen::Vector2d> pts, Colour stroke, double width = 1.0,
                double dash_px = 0.0);
  void circle(const Eigen::Vector2d& c, double r, std::optional<Colour> fill,
              std::optional<Colour> stroke, double width = 1.0);
  void text(const Eigen::Vector2d& at, const std::string& s, double font_px, Colour colour,
            bool centred = false, bool bold = false, bool halo = false);
  /// A polyline with a filled arrowhead at its last point.
  void arrow(std::vector<Eigen::Vector2d> pts, Colour colour, double width, double dash_px,
             double head_px);

 private:
  int width_, height_;
  std::vector<Item> items_;
};

using report::xmlEscape;  // src/report/xml.hpp

std::string toSvg(const Canvas& canvas);
std::vector<std::uint8_t> toPng(const Canvas& canvas);

}  // namespace tableclear::report::detail
