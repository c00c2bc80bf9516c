#include "tableclear/report/top_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <fmt/core.h>

#include "canvas.hpp"

#include "tableclear/core/error.hpp"

namespace tableclear::report {

using detail::Canvas;
using detail::Colour;

namespace {

// Text drawn into pictures stays ASCII: OpenCV's Hershey fonts have nothing else.
const Colour kInk{30, 30, 30};
const Colour kTableFill{238, 230, 214};
const Colour kTableEdge{170, 150, 120};
const Colour kPush{90, 90, 90};
const Colour kPushInfeasible{175, 175, 175};
const Colour kGrasp{165, 120, 205};
const Colour kBlockGrasp{214, 39, 40};
const Colour kBlockPush{31, 119, 180};
const Colour kOn{44, 160, 44};
const Colour kHighlight{255, 176, 0};
const Colour kSingulate{0, 140, 130};

Colour objectFill(std::size_t i) {
  static const std::array<Colour, 10> palette = {
      Colour{174, 199, 232}, Colour{255, 187, 120}, Colour{152, 223, 138}, Colour{255, 152, 150},
      Colour{197, 176, 213}, Colour{196, 156, 148}, Colour{247, 182, 210}, Colour{219, 219, 141},
      Colour{158, 218, 229}, Colour{199, 199, 199}};
  return palette[i % palette.size()];
}

Eigen::Vector2d xy(const Eigen::Vector3d& v) { return {v.x(), v.y()}; }

/// Scene (x, y) → picture pixels: +x up, +y left.
struct Frame {
  double x1 = 0, y1 = 0, scale = 1;
  Eigen::Vector2d px(const Eigen::Vector2d& p) const {
    return {(y1 - p.y()) * scale, (x1 - p.x()) * scale};
  }
  std::vector<Eigen::Vector2d> px(const std::vector<Eigen::Vector2d>& ps) const {
    std::vector<Eigen::Vector2d> out;
    out.reserve(ps.size());
    for (const auto& p : ps) out.push_back(px(p));
    return out;
  }
};

/// Rectangle centred at c with half extents a along u and b along v.
std::vector<Eigen::Vector2d> rect(const Eigen::Vector2d& c, const Eigen::Vector2d& u, double a,
                                  const Eigen::Vector2d& v, double b) {
  return {c + a * u + b * v, c - a * u + b * v, c - a * u - b * v, c + a * u - b * v};
}

/// The open gripper's footprint at a grasp: two fingers, and the palm that spans them.
struct GripperFootprint {
  std::vector<Eigen::Vector2d> finger1, finger2, palm;
};

GripperFootprint gripperFootprint(const ObjectView& o, const geometry::GripperParams& g) {
  const Eigen::Vector2d y = o.grasp_closing.normalized();
  const Eigen::Vector2d x(-y.y(), y.x());
  const double off = 0.5 * (g.opening_m + g.finger_width_m);
  GripperFootprint f;
  f.finger1 = rect(o.grasp_xy + off * y, x, 0.5 * g.depth_m, y, 0.5 * g.finger_width_m);
  f.finger2 = rect(o.grasp_xy - off * y, x, 0.5 * g.depth_m, y, 0.5 * g.finger_width_m);
  f.palm = rect(o.grasp_xy, x, 0.5 * g.depth_m, y, 0.5 * g.opening_m + g.finger_width_m);
  return f;
}

/// The drawn length of a push, m: its length, at least 1.5 cm; infeasible pushes 2 cm stubs.
double drawnPushLength(const PushView& p) {
  return p.feasible ? std::max(p.length_m, 0.015) : 0.02;
}

/// Points of a quadratic Bézier from a to b bulging `bend` pixels to the left of a→b.
std::vector<Eigen::Vector2d> curve(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   double bend) {
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return {a, b};
  const Eigen::Vector2d n(d.y() / len, -d.x() / len);
  const Eigen::Vector2d c = 0.5 * (a + b) + bend * n;
  std::vector<Eigen::Vector2d> pts;
  const int k = std::abs(bend) < 0.5 ? 1 : 16;
  for (int i = 0; i <= k; ++i) {
    const double t = static_cast<double>(i) / k;
    pts.push_back((1 - t) * (1 - t) * a + 2 * (1 - t) * t * c + t * t * b);
  }
  return pts;
}

std::string cm(double m) { return fmt::format("{:.0f}cm", m * 100.0); }

std::string actionText(const symbolic::Action& a, const symbolic::State& s) {
  return symbolic::toString(a, s);
}

}  // namespace

void TopViewOptions::validate() const {
  if (!(pixels_per_m > 0) || !std::isfinite(pixels_per_m)) {
    throw InvalidArgument("TopViewOptions: pixels_per_m must be > 0, got " +
                          std::to_string(pixels_per_m));
  }
  if (max_side_px < 50) throw InvalidArgument("TopViewOptions: max_side_px must be >= 50");
  if (!(margin_m >= 0)) throw InvalidArgument("TopViewOptions: margin_m must be >= 0");
}

std::optional<SingulationView> singulationView(const geometry::ObjectState& o) {
  if (!o.ambiguous) return std::nullopt;
  SingulationView s;
  const geometry::PushInfo& p = o.singulation.push;
  s.from = xy(o.singulation.part_centroid);
  const Eigen::Vector2d dir = xy(p.direction);
  s.direction = dir.norm() > 1e-9 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d::UnitX();
  s.length_m = p.length_m;
  s.cost = p.cost;
  s.feasible = p.feasible();
  s.status = geometry::pushStatusName(p.status);
  return s;
}

StateView stateView(const std::vector<ObjectModel>& models, const TablePlane& table,
                    const geometry::StateResult& result, const geometry::GripperParams& gripper) {
  if (models.size() != result.objects.size() || models.size() != result.state.objects.size()) {
    throw InvalidArgument("stateView: " + std::to_string(models.size()) + " models but " +
                          std::to_string(result.objects.size()) + " object states");
  }
  StateView v;
  v.gripper = gripper;
  v.state = result.state;
  for (const auto& p : table.outline) v.table_outline.push_back(xy(p));
  for (std::size_t i = 0; i < models.size(); ++i) {
    const ObjectModel& m = models[i];
    const geometry::ObjectState& os = result.objects[i];
    ObjectView o;
    o.name = m.name;
    for (const auto& p : m.footprint) o.outline.push_back(xy(p));
    if (o.outline.size() < 3) {
      const Eigen::Vector2d c = xy(m.box.pose.translation());
      o.outline = rect(c, xy(m.axis1).normalized(), 0.5 * m.box.size.x(), xy(m.axis2).normalized(),
                       0.5 * m.box.size.y());
    }
    o.centroid = xy(m.centroid);
    o.top_z = m.box.pose.translation().z() + 0.5 * m.box.size.z();
    o.graspable = os.grasp.fits;
    o.grasp_xy = xy(os.grasp.pose.translation());
    const Eigen::Vector2d closing = xy(os.grasp.pose.linear().col(1));
    o.grasp_closing = closing.norm() > 1e-9 ? closing.normalized() : xy(m.axis2);
    o.singulation = singulationView(os);
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      const geometry::PushInfo& p = os.pushes[static_cast<std::size_t>(d)];
      PushView& pv = o.pushes[static_cast<std::size_t>(d)];
      const Eigen::Vector2d dir = xy(p.direction);
      pv.direction = dir.norm() > 1e-9 ? dir.normalized() : xy(geometry::pushDirection(m, d));
      pv.length_m = p.length_m;
      pv.cost = p.cost;
      pv.feasible = p.feasible();
      pv.status = geometry::pushStatusName(p.status);
    }
    v.objects.push_back(std::move(o));
  }
  return v;
}

void planView(StateView& view, const symbolic::PlannerOptions& options) {
  const symbolic::PlanResult r = symbolic::plan(view.state, options);
  view.plan.clear();
  view.plan_note.clear();
  if (r.status == symbolic::PlanStatus::kSolved) {
    view.plan = r.plan;
    if (r.plan.empty()) view.plan_note = "nothing to do";
  } else {
    view.plan_note = std::string(symbolic::planStatusName(r.status)) +
                     (r.message.empty() ? "" : ": " + r.message);
  }
}

namespace {

/// The picture's frame and size: bounds of the objects, their pushes and grasps (the table only
/// when there is nothing else), plus the margin, at the scale that keeps within max_side_px.
struct Layout {
  Frame frame;
  int width = 0;
  int pic_height = 0;  ///< the picture above the legend
};

/// A growing axis-aligned box in scene (x, y).
struct Bounds {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  void grow(const Eigen::Vector2d& p) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
    y1 = std::max(y1, p.y());
  }
  bool valid() const { return x1 > x0 && y1 > y0; }
};

Layout layout(const StateView& v, const TopViewOptions& opt) {
  Bounds r;
  for (const auto& o : v.objects) {
    for (const auto& p : o.outline) r.grow(p);
    for (const auto& p : o.pushes) r.grow(o.centroid + drawnPushLength(p) * p.direction);
    if (o.graspable) {
      for (const auto& p : gripperFootprint(o, v.gripper).palm) r.grow(p);
    }
  }
  if (!r.valid()) {
    for (const auto& p : v.table_outline) r.grow(p);
  }
  if (!r.valid()) r.x0 = 0.3, r.x1 = 0.9, r.y0 = -0.3, r.y1 = 0.3;
  r.x0 -= opt.margin_m, r.x1 += opt.margin_m, r.y0 -= opt.margin_m, r.y1 += opt.margin_m;
  Layout l;
  l.frame.x1 = r.x1;
  l.frame.y1 = r.y1;
  l.frame.scale = std::min(opt.pixels_per_m, opt.max_side_px / std::max(r.x1 - r.x0, r.y1 - r.y0));
  l.width = std::max(320, static_cast<int>(std::ceil((r.y1 - r.y0) * l.frame.scale)));
  l.pic_height = static_cast<int>(std::ceil((r.x1 - r.x0) * l.frame.scale));
  return l;
}

const std::string& objectName(const symbolic::State& s, int i) {
  return s.objects[static_cast<std::size_t>(i)].name;
}

/// The plan's caption lines: its size and cost, then its steps wrapped at about `width` pixels.
void planCaption(const StateView& v, int width, std::vector<std::string>* caption) {
  const symbolic::State& s = v.state;
  int cost = 0;
  std::string steps;
  for (const auto& a : v.plan) {
    cost += symbolic::actionCost(a, s);
    steps += (steps.empty() ? "" : " ") + actionText(a, s);
  }
  caption->push_back(fmt::format("plan ({} actions, cost {}): ", v.plan.size(), cost));
  const std::size_t chars = std::max<std::size_t>(30, static_cast<std::size_t>(width / 7));
  std::size_t start = 0;
  while (start < steps.size()) {
    std::size_t end = std::min(steps.size(), start + chars);
    if (end < steps.size()) {
      // Back to the last space of this line only: rfind from `end` would scan to the text's
      // start on a line without one (a 10 MB name: quadratic).
      std::size_t sp = end;
      while (sp > start && steps[sp] != ' ') --sp;
      if (sp > start) end = sp;
    }
    caption->push_back("  " + steps.substr(start, end - start));
    start = end + (end < steps.size() && steps[end] == ' ' ? 1 : 0);
  }
}

/// Caption lines (ASCII): title, plan, ik flags, objects out of the goal.
std::vector<std::string> captionLines(const StateView& v, int width) {
  const symbolic::State& s = v.state;
  std::vector<std::string> caption;
  if (!v.title.empty()) caption.push_back(v.title);
  if (!v.plan.empty()) {
    planCaption(v, width, &caption);
  } else if (!v.plan_note.empty()) {
    caption.push_back("plan: " + v.plan_note);
  }
  std::string ik;
  for (int o : s.ik_unfeasible_grasp) ik += " grasp " + objectName(s, o) + ";";
  for (const auto& f2 : s.ik_unfeasible_dir) {
    ik += " push " + objectName(s, f2.object) + " " + symbolic::directionName(f2.dir) + ";";
  }
  if (!ik.empty()) caption.push_back("out of reach (IK):" + ik);
  std::string out_of_goal;
  for (std::size_t i = 0; i < v.objects.size(); ++i) {
    if (!s.objects[i].in_goal) out_of_goal += " " + s.objects[i].name;
  }
  if (!out_of_goal.empty()) caption.push_back("dropped from the goal:" + out_of_goal);
  return caption;
}

/// What every layer of the drawing shares: the canvas, the view, its frame, the id prefix and
/// the plan's first action (highlighted).
struct Painter {
  Canvas& c;
  const StateView& v;
  const Frame& f;
  const std::string& pre;
  std::optional<symbolic::Action> first;

  const symbolic::State& state() const { return v.state; }
  std::size_t size() const { return v.objects.size(); }
  const std::string& name(int i) const { return objectName(v.state, i); }

  bool firstIs(symbolic::Action::Kind k, int o, int d) const {
    return first && first->kind == k && first->object == o &&
           (k != symbolic::Action::Kind::kPush || first->dir == d);
  }

  bool hasSingulation() const {
    return std::any_of(v.objects.begin(), v.objects.end(),
                       [](const ObjectView& o) { return o.singulation.has_value(); });
  }

  void table() {
    if (v.table_outline.size() < 3) return;
    c.beginGroup(pre + "table", "table");
    c.polygon(f.px(v.table_outline), kTableFill, kTableEdge, 2.0);
    c.endGroup();
  }

  /// Objects, lowest first so a stacked object is drawn over its support; the first action's
  /// object haloed (under the objects).
  void objects() {
    std::vector<std::size_t> order(size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return v.objects[a].top_z < v.objects[b].top_z;
    });
    for (std::size_t i : order) {
      const ObjectView& o = v.objects[i];
      c.beginGroup(pre + "object-" + o.name, "object");
      if (first && first->object == static_cast<int>(i))
        c.polygon(f.px(o.outline), std::nullopt, kHighlight, 7.0);
      c.polygon(f.px(o.outline), objectFill(i), kInk, 1.2, state().objects[i].in_goal ? 0.0 : 4.0);
      c.endGroup();
    }
  }

  /// Grasps: the open gripper's footprint.
  void grasps() {
    for (std::size_t i = 0; i < size(); ++i) {
      const ObjectView& o = v.objects[i];
      if (!o.graspable || !state().objects[i].grasp_feasible) continue;
      const bool planned = firstIs(symbolic::Action::Kind::kGrasp, static_cast<int>(i), 0);
      const Colour col = planned ? kHighlight : kGrasp;
      const GripperFootprint g = gripperFootprint(o, v.gripper);
      c.beginGroup(pre + "grasp-" + o.name, planned ? "grasp planned" : "grasp");
      c.polygon(f.px(g.palm), std::nullopt, col, 1.0, 3.0);
      c.polygon(f.px(g.finger1), std::nullopt, col, planned ? 3.0 : 1.2);
      c.polygon(f.px(g.finger2), std::nullopt, col, planned ? 3.0 : 1.2);
      c.circle(f.px(o.grasp_xy), 2.0, col, std::nullopt);
      c.endGroup();
    }
  }

  /// Push d of object i: an arrow from the centroid, as long as the push, and its label.
  void push(std::size_t i, int d) {
    const ObjectView& o = v.objects[i];
    const PushView& p = o.pushes[static_cast<std::size_t>(d)];
    const bool feasible =
        p.feasible && state().objects[i].push_feasible[static_cast<std::size_t>(d)];
    const bool planned = firstIs(symbolic::Action::Kind::kPush, static_cast<int>(i), d);
    std::string cls = "push";
    if (!feasible) cls += " infeasible";
    if (planned) cls += " planned";
    c.beginGroup(pre + "push-" + o.name + "-" + symbolic::directionName(d), cls);
    PushView shown = p;
    shown.feasible = feasible;
    const Eigen::Vector2d a = f.px(o.centroid);
    const Eigen::Vector2d b = f.px(o.centroid + drawnPushLength(shown) * p.direction);
    if (planned) c.arrow({a, b}, kHighlight, 5.0, 0.0, 14.0);
    c.arrow({a, b}, feasible ? kPush : kPushInfeasible, feasible ? 1.3 : 1.0, feasible ? 0.0 : 3.0,
            7.0);
    const Eigen::Vector2d dir_px =
        (b - a).norm() > 1e-9 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d(1, 0);
    std::string text = fmt::format("d{}", d + 1);
    if (feasible) {
      text += " " + cm(p.length_m);
      const int cost = state().objects[i].push_cost[static_cast<std::size_t>(d)];
      if (cost > 1) text += fmt::format(" c{}", cost);
    } else {
      text += " x";
    }
    // Beyond the tip, clear of it whatever the direction (text ~0.55 em a character).
    const double half_w = 0.5 * 0.55 * 9.0 * static_cast<double>(text.size());
    const Eigen::Vector2d label =
        b + Eigen::Vector2d((half_w + 4.0) * dir_px.x(), 8.0 * dir_px.y() + 3.5);
    c.text(label, text, 9.0, feasible ? kPush : kPushInfeasible, true, false, true);
    c.endGroup();
  }

  void pushes() {
    for (std::size_t i = 0; i < size(); ++i) {
      for (int d = 0; d < symbolic::kNumDirections; ++d) push(i, d);
    }
  }

  /// An ambiguous object's singulation: a push arrow in its own colour from the end part.
  void singulations() {
    for (std::size_t i = 0; i < size(); ++i) {
      const ObjectView& o = v.objects[i];
      if (!o.singulation) continue;
      const SingulationView& s = *o.singulation;
      const bool feasible = s.feasible && state().objects[i].singulate_feasible;
      const bool planned = firstIs(symbolic::Action::Kind::kSingulate, static_cast<int>(i), 0);
      std::string cls = "singulate";
      if (!feasible) cls += " infeasible";
      if (planned) cls += " planned";
      c.beginGroup(pre + "singulate-" + o.name, cls);
      const Eigen::Vector2d a = f.px(s.from);
      const Eigen::Vector2d b = f.px(s.from + (feasible ? s.length_m : 0.02) * s.direction);
      if (planned) c.arrow({a, b}, kHighlight, 5.0, 0.0, 14.0);
      c.arrow({a, b}, feasible ? kSingulate : kPushInfeasible, 2.0, feasible ? 0.0 : 3.0, 9.0);
      std::string text = "sing";
      if (feasible) {
        text += " " + cm(s.length_m);
        const int cost = state().objects[i].singulate_cost;
        if (cost > 1) text += fmt::format(" c{}", cost);
      } else {
        text += " x";
      }
      const Eigen::Vector2d dir_px =
          (b - a).norm() > 1e-9 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d(1, 0);
      const double half_w = 0.5 * 0.55 * 9.0 * static_cast<double>(text.size());
      const Eigen::Vector2d label =
          b + Eigen::Vector2d((half_w + 4.0) * dir_px.x(), 8.0 * dir_px.y() + 3.5);
      c.text(label, text, 9.0, feasible ? kSingulate : kPushInfeasible, true, false, true);
      c.endGroup();
    }
  }

  /// The ends of a relation arrow, in pixels. Stacked objects share a centroid: aim at the far
  /// edge of the other's footprint instead.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> endpoints(int from, int to) const {
    const Eigen::Vector2d a = f.px(v.objects[static_cast<std::size_t>(from)].centroid);
    Eigen::Vector2d b = f.px(v.objects[static_cast<std::size_t>(to)].centroid);
    if ((b - a).norm() < 18.0) {
      double best = -1;
      for (const auto& q : v.objects[static_cast<std::size_t>(to)].outline) {
        const Eigen::Vector2d pq = f.px(q);
        if ((pq - a).norm() > best) best = (pq - a).norm(), b = pq;
      }
    }
    return std::make_pair(a, b);
  }

  /// One relation arrow, blocker (or top object) → the other.
  void relation(const std::string& id, const std::string& cls, int from, int to, Colour col,
                double line_w, double dash, double bend_frac, const std::string& label,
                bool visible = true) {
    auto [a, b] = endpoints(from, to);
    const double len = (b - a).norm();
    if (len > 1e-6) {
      // Leave the centres (and the names written there) free.
      const Eigen::Vector2d u = (b - a) / len;
      const double trim = std::min(10.0, 0.2 * len);
      a += trim * u;
      b -= trim * u;
    }
    const auto pts = curve(a, b, bend_frac * len);
    c.beginGroup(pre + id, "relation " + cls);
    if (visible) c.arrow(pts, col, line_w, dash, 9.0);
    if (!label.empty())
      c.text(pts[pts.size() / 2] + Eigen::Vector2d(0, -3), label, 9.0, col, true, false, true);
    c.endGroup();
  }

  /// block_push: one element per fact, but the facts of one (blocker, pushed) pair share one
  /// arrow, labelled with all their directions, drawn once.
  void blockPushRelations() {
    const symbolic::State& s = state();
    std::map<std::pair<int, int>, std::string> dirs;
    for (const auto& r : s.block_push) {
      std::string& l = dirs[{r.blocker, r.pushed}];
      l += (l.empty() ? "d" : ",") + std::to_string(r.dir + 1);
    }
    std::set<std::pair<int, int>> drawn;
    for (const auto& r : s.block_push) {
      const std::pair<int, int> pair{r.blocker, r.pushed};
      const bool first_of_pair = drawn.insert(pair).second;
      relation("block_push-" + name(r.blocker) + "-" + name(r.pushed) + "-" +
                   symbolic::directionName(r.dir),
               "block_push", r.blocker, r.pushed, kBlockPush, 1.4, 5.0, 0.25,
               first_of_pair ? dirs[pair] : "", first_of_pair);
    }
  }

  /// Relations: one arrow per fact.
  void relations() {
    const symbolic::State& s = state();
    for (const auto& r : s.on) {
      relation("on-" + name(r.top) + "-" + name(r.bottom), "on", r.top, r.bottom, kOn, 2.5, 0.0,
               0.0, "on");
    }
    for (const auto& r : s.block_grasp) {
      relation("block_grasp-" + name(r.blocker) + "-" + name(r.blocked), "block_grasp", r.blocker,
               r.blocked, kBlockGrasp, 1.8, 0.0, 0.12, "");
    }
    blockPushRelations();
  }

  /// Names on top of everything, then the first action's mark.
  void labels() {
    const symbolic::State& s = state();
    c.beginGroup(pre + "labels", "labels");
    for (std::size_t i = 0; i < size(); ++i) {
      const ObjectView& o = v.objects[i];
      const bool stacked_top = std::any_of(s.on.begin(), s.on.end(), [&](const symbolic::On& r) {
        return r.top == static_cast<int>(i);
      });
      // A stacked object's name goes a line higher than its support's.
      c.text(f.px(o.centroid) + Eigen::Vector2d(0, stacked_top ? -8.0 : 5.0), o.name, 12.0, kInk,
             true, true, true);
    }
    c.endGroup();
    if (first) {
      c.beginGroup(pre + "first-action", "highlight");
      const Eigen::Vector2d at = f.px(v.objects[static_cast<std::size_t>(first->object)].centroid);
      c.circle(at, 4.0, kHighlight, kInk, 1.0);
      c.endGroup();
    }
  }

  /// Legend and caption below the picture.
  void legend(int width, int pic_height, int line_px, const std::vector<std::string>& caption) {
    double y = pic_height + 6.0;
    c.beginGroup(pre + "legend", "legend");
    c.polyline({{0, static_cast<double>(pic_height)},
                {static_cast<double>(width), static_cast<double>(pic_height)}},
               Colour{200, 200, 200}, 1.0);
    struct Key {
      const char* text;
      Colour col;
      double dash;
      double width;
    };
    std::vector<std::vector<Key>> keys = {
        {{"block_grasp B->A", kBlockGrasp, 0.0, 1.8},
         {"block_push B->A dK", kBlockPush, 5.0, 1.4},
         {"on top->bottom", kOn, 0.0, 2.5}},
        {{"push dK length cost", kPush, 0.0, 1.3},
         {"grasp: open gripper", kGrasp, 3.0, 1.5},
         {"first action", kHighlight, 0.0, 5.0}},
    };
    if (hasSingulation()) keys.push_back({{"singulate: end part pushed", kSingulate, 0.0, 2.0}});
    const double col_w = width / 3.0;
    for (const auto& row : keys) {
      y += line_px;
      for (std::size_t k = 0; k < row.size(); ++k) {
        const double x = 8.0 + k * col_w;
        c.arrow({{x, y - 4.0}, {x + 26.0, y - 4.0}}, row[k].col, row[k].width, row[k].dash, 7.0);
        c.text({x + 32.0, y}, row[k].text, 11.0, kInk);
      }
    }
    for (const auto& line : caption) {
      y += line_px;
      c.text({8.0, y}, line, 11.0, kInk);
    }
    c.endGroup();
  }
};

Canvas draw(const StateView& v, const TopViewOptions& opt) {
  opt.validate();
  const std::size_t n = v.objects.size();
  if (v.state.numObjects() != static_cast<int>(n)) {
    throw InvalidArgument("renderSvg: the view has " + std::to_string(n) +
                          " objects but its state " + std::to_string(v.state.numObjects()));
  }
  const Layout l = layout(v, opt);
  const std::vector<std::string> caption = captionLines(v, l.width);
  const bool singulation = std::any_of(v.objects.begin(), v.objects.end(), [](const ObjectView& o) {
    return o.singulation.has_value();
  });
  const int legend_rows = opt.legend ? (singulation ? 3 : 2) : 0;
  const int line_px = 16;
  const int footer =
      opt.legend ? 10 + line_px * (legend_rows + static_cast<int>(caption.size())) : 0;
  Canvas c(l.width, l.pic_height + footer);
  Painter painter{c, v, l.frame, opt.id_prefix, std::nullopt};
  if (!v.plan.empty()) painter.first = v.plan.front();
  painter.table();
  painter.objects();
  painter.grasps();
  painter.pushes();
  painter.singulations();
  painter.relations();
  painter.labels();
  if (opt.legend) painter.legend(l.width, l.pic_height, line_px, caption);
  return c;
}

}  // namespace

std::string renderSvg(const StateView& view, const TopViewOptions& options) {
  return detail::toSvg(draw(view, options));
}

std::vector<std::uint8_t> renderPng(const StateView& view, const TopViewOptions& options) {
  return detail::toPng(draw(view, options));
}

}  // namespace tableclear::report
