#include "tableclear/report/documents.hpp"

#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::report {
namespace {

InputError bad(const std::string& source, const std::string& key, const std::string& expected) {
  return JsonReader(source).bad(key, expected);
}

/// A key the drawing needs.
const Eigen::Vector3d& needed(const std::optional<Eigen::Vector3d>& v, const std::string& source,
                              const std::string& key) {
  if (!v) throw bad(source, key, "an array of 3 numbers");
  return *v;
}

}  // namespace

std::string documentFormat(const std::string& text, const std::string& source) {
  const nlohmann::json doc = JsonReader(source).parse(text);
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string()) {
    throw bad(source, "format",
              "a string naming the document's format (e.g. \"tableclear-state/1\")");
  }
  return doc["format"].get<std::string>();
}

StateView stateView(const geometry::StateDocument& document, const std::string& source) {
  StateView v;
  v.title = "state of '" + (document.scene.empty() ? std::string("?") : document.scene) + "' (" +
            source + ")";
  v.state = document.state;
  for (std::size_t i = 0; i < document.objects.size(); ++i) {
    const geometry::StateDocumentObject& o = document.objects[i];
    const symbolic::ObjectInfo& info = v.state.objects.at(i);
    const std::string key = "objects[" + std::to_string(i) + "]";
    const Eigen::Vector3d& centroid = needed(o.centroid, source, key + ".centroid");
    const Eigen::Vector3d& a1 = needed(o.axis1, source, key + ".axis1");
    const Eigen::Vector3d& a2 = needed(o.axis2, source, key + ".axis2");
    const Eigen::Vector3d& size = needed(o.size, source, key + ".size");
    const Eigen::Vector2d u(a1.x(), a1.y()), w(a2.x(), a2.y());
    if (u.norm() < 1e-9 || w.norm() < 1e-9) {
      throw bad(source, key + ".axis1/axis2", "directions along the table");
    }
    ObjectView ov;
    ov.name = info.name;
    const Eigen::Vector2d c(centroid.x(), centroid.y());
    const Eigen::Vector2d un = u.normalized(), wn = w.normalized();
    const double a = 0.5 * size.x(), b = 0.5 * size.y();
    ov.outline = {c + a * un + b * wn, c - a * un + b * wn, c - a * un - b * wn,
                  c + a * un - b * wn};
    ov.centroid = c;
    ov.top_z = o.top_centroid ? o.top_centroid->z() : centroid.z() + 0.5 * size.z();
    ov.graspable = info.grasp_feasible;
    ov.grasp_xy =
        o.grasp_position ? Eigen::Vector2d(o.grasp_position->x(), o.grasp_position->y()) : c;
    ov.grasp_closing = wn;
    for (int d = 0; d < symbolic::kNumDirections; ++d) {
      PushView& p = ov.pushes[static_cast<std::size_t>(d)];
      p.direction = (d < 2 ? un : wn) * (d % 2 == 0 ? 1.0 : -1.0);
      p.cost = info.push_cost[static_cast<std::size_t>(d)];
      p.feasible = info.push_feasible[static_cast<std::size_t>(d)];
      p.status = "not in the document";
    }
    v.objects.push_back(std::move(ov));
  }
  for (const geometry::StateDocumentPush& p : document.pushes) {
    PushView& pv =
        v.objects.at(static_cast<std::size_t>(p.object)).pushes.at(static_cast<std::size_t>(p.dir));
    if (p.direction && Eigen::Vector2d(p.direction->x(), p.direction->y()).norm() > 1e-9) {
      pv.direction = Eigen::Vector2d(p.direction->x(), p.direction->y()).normalized();
    }
    if (p.length_m) pv.length_m = *p.length_m;
    pv.status = p.status ? *p.status : std::string(pv.feasible ? "feasible" : "infeasible");
  }
  return v;
}

StateView stateViewFromJson(const std::string& text, const std::string& source) {
  return stateView(geometry::stateFromJson(text, source), source);
}

}  // namespace tableclear::report
