// PerceptionOptions: validation and JSON (config file and --set key=value).

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::perception {
namespace {

using json = nlohmann::json;
using Field = std::variant<double PerceptionOptions::*, int PerceptionOptions::*,
                           bool PerceptionOptions::*, Eigen::Vector3d PerceptionOptions::*>;

struct NamedField {
  const char* name;
  Field field;
};

/// Every option, by the name it has in JSON (= its C++ field name).
const std::vector<NamedField>& fields() {
  using O = PerceptionOptions;
  static const std::vector<NamedField> table = {
      {"min_range_m", &O::min_range_m},
      {"max_range_m", &O::max_range_m},
      {"crop_min", &O::crop_min},
      {"crop_max", &O::crop_max},
      {"decimation", &O::decimation},
      {"downsample_leaf_m", &O::downsample_leaf_m},
      {"outlier_neighbours", &O::outlier_neighbours},
      {"outlier_stddev", &O::outlier_stddev},
      {"plane_threshold_m", &O::plane_threshold_m},
      {"plane_max_iterations", &O::plane_max_iterations},
      {"plane_max_tilt_deg", &O::plane_max_tilt_deg},
      {"plane_max_view_angle_deg", &O::plane_max_view_angle_deg},
      {"plane_max_tries", &O::plane_max_tries},
      {"plane_min_inliers", &O::plane_min_inliers},
      {"prism_min_height_m", &O::prism_min_height_m},
      {"prism_max_height_m", &O::prism_max_height_m},
      {"voxel_resolution_m", &O::voxel_resolution_m},
      {"seed_resolution_m", &O::seed_resolution_m},
      {"color_importance", &O::color_importance},
      {"spatial_importance", &O::spatial_importance},
      {"normal_importance", &O::normal_importance},
      {"concavity_tolerance_deg", &O::concavity_tolerance_deg},
      {"smoothness_threshold", &O::smoothness_threshold},
      {"min_segment_supervoxels", &O::min_segment_supervoxels},
      {"use_extended_convexity", &O::use_extended_convexity},
      {"use_sanity_criterion", &O::use_sanity_criterion},
      {"color_split_width_m", &O::color_split_width_m},
      {"color_split_distance", &O::color_split_distance},
      {"color_split_brightness", &O::color_split_brightness},
      {"seam_band_m", &O::seam_band_m},
      {"min_object_points", &O::min_object_points},
      {"top_cell_m", &O::top_cell_m},
      {"min_object_width_m", &O::min_object_width_m},
      {"merge_overlap_fraction", &O::merge_overlap_fraction},
      {"stack_tolerance_m", &O::stack_tolerance_m},
      {"wall_max_width_m", &O::wall_max_width_m},
      {"wall_merge_gap_m", &O::wall_merge_gap_m},
      {"merge_stack_base", &O::merge_stack_base},
      {"notch_split_width_m", &O::notch_split_width_m},
      {"notch_min_depth_m", &O::notch_min_depth_m},

      {"table_edge_margin_m", &O::table_edge_margin_m},
      {"image_border_px", &O::image_border_px},
      {"image_border_fraction", &O::image_border_fraction},
      {"verbose", &O::verbose},
  };
  return table;
}

/// Sets one field from a JSON value; returns what was expected when the type is wrong.
std::string assign(PerceptionOptions* o, const NamedField& f, const json& v) {
  if (const auto* pd = std::get_if<double PerceptionOptions::*>(&f.field)) {
    if (!v.is_number()) return "a number";
    o->** pd = v.get<double>();
  } else if (const auto* pi = std::get_if<int PerceptionOptions::*>(&f.field)) {
    if (!v.is_number_integer()) return "an integer";
    const auto x = v.get<long long>();
    if (x < -1000000000LL || x > 1000000000LL) return "an integer of at most 1e9";
    o->** pi = static_cast<int>(x);
  } else if (const auto* pb = std::get_if<bool PerceptionOptions::*>(&f.field)) {
    if (!v.is_boolean()) return "true or false";
    o->** pb = v.get<bool>();
  } else if (const auto* pv = std::get_if<Eigen::Vector3d PerceptionOptions::*>(&f.field)) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number()) {
      return "an array of 3 numbers";
    }
    o->** pv = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  return "";
}

const NamedField* findField(const std::string& key) {
  for (const auto& f : fields()) {
    if (key == f.name) return &f;
  }
  return nullptr;
}

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw InvalidArgument("PerceptionOptions::" + what + ", got " + std::to_string(value));
}

}  // namespace

void PerceptionOptions::validate() const {
  require(min_range_m >= 0, "min_range_m must be >= 0", min_range_m);
  require(max_range_m > min_range_m, "max_range_m must be > min_range_m", max_range_m);
  for (int k = 0; k < 3; ++k) {
    require(!std::isnan(crop_min[k]) && !std::isnan(crop_max[k]) && crop_min[k] < crop_max[k],
            "crop_min must be below crop_max on every axis (axis " + std::to_string(k) + ")",
            crop_min[k]);
  }
  require(decimation >= 1 && decimation <= 64, "decimation must be in [1, 64]", decimation);
  require(downsample_leaf_m == 0 || (downsample_leaf_m >= 1e-4 && downsample_leaf_m <= 0.1),
          "downsample_leaf_m must be 0 (off) or in [1e-4, 0.1] m", downsample_leaf_m);
  require(outlier_neighbours >= 1 && outlier_neighbours <= 1000,
          "outlier_neighbours must be in [1, 1000]", outlier_neighbours);
  require(outlier_stddev > 0, "outlier_stddev must be > 0", outlier_stddev);
  require(plane_threshold_m > 0 && plane_threshold_m < 1, "plane_threshold_m must be in (0, 1) m",
          plane_threshold_m);
  require(plane_max_iterations >= 1, "plane_max_iterations must be >= 1", plane_max_iterations);
  require(plane_max_tilt_deg > 0 && plane_max_tilt_deg <= 90,
          "plane_max_tilt_deg must be in (0, 90]", plane_max_tilt_deg);
  require(plane_max_view_angle_deg > 0 && plane_max_view_angle_deg <= 90,
          "plane_max_view_angle_deg must be in (0, 90]", plane_max_view_angle_deg);
  require(plane_max_tries >= 1 && plane_max_tries <= 100, "plane_max_tries must be in [1, 100]",
          plane_max_tries);
  require(plane_min_inliers >= 3, "plane_min_inliers must be >= 3", plane_min_inliers);
  require(prism_min_height_m >= 0, "prism_min_height_m must be >= 0", prism_min_height_m);
  require(prism_max_height_m > prism_min_height_m,
          "prism_max_height_m must be > prism_min_height_m", prism_max_height_m);
  require(voxel_resolution_m >= 1e-4 && voxel_resolution_m <= 0.5,
          "voxel_resolution_m must be in [1e-4, 0.5] m", voxel_resolution_m);
  require(seed_resolution_m > voxel_resolution_m && seed_resolution_m <= 2,
          "seed_resolution_m must be in (voxel_resolution_m, 2] m", seed_resolution_m);
  require(color_importance >= 0, "color_importance must be >= 0", color_importance);
  require(spatial_importance >= 0, "spatial_importance must be >= 0", spatial_importance);
  require(normal_importance >= 0, "normal_importance must be >= 0", normal_importance);
  require(concavity_tolerance_deg >= 0 && concavity_tolerance_deg <= 180,
          "concavity_tolerance_deg must be in [0, 180]", concavity_tolerance_deg);
  require(smoothness_threshold > 0, "smoothness_threshold must be > 0", smoothness_threshold);
  require(color_split_width_m >= 0, "color_split_width_m must be >= 0", color_split_width_m);
  require(color_split_distance >= 0, "color_split_distance must be >= 0", color_split_distance);
  require(color_split_brightness > 0, "color_split_brightness must be > 0", color_split_brightness);
  require(seam_band_m >= 0 && seam_band_m <= 0.1, "seam_band_m must be in [0, 0.1]", seam_band_m);
  require(min_segment_supervoxels >= 0, "min_segment_supervoxels must be >= 0",
          min_segment_supervoxels);
  require(min_object_points >= 3, "min_object_points must be >= 3", min_object_points);
  require(top_cell_m == 0 || (top_cell_m >= 1e-4 && top_cell_m <= 0.05),
          "top_cell_m must be 0 (off) or in [1e-4, 0.05] m", top_cell_m);
  require(min_object_width_m >= 0 && min_object_width_m < 1,
          "min_object_width_m must be in [0, 1) m", min_object_width_m);
  require(merge_overlap_fraction > 0, "merge_overlap_fraction must be > 0 (> 1: never merge)",
          merge_overlap_fraction);
  require(image_border_px >= 0, "image_border_px must be >= 0", image_border_px);
  require(image_border_fraction >= 0 && image_border_fraction <= 1,
          "image_border_fraction must be in [0, 1]", image_border_fraction);
  require(stack_tolerance_m >= 0 && stack_tolerance_m < 1, "stack_tolerance_m must be in [0, 1) m",
          stack_tolerance_m);
  require(wall_max_width_m >= 0 && wall_max_width_m < 1, "wall_max_width_m must be in [0, 1) m",
          wall_max_width_m);
  require(wall_merge_gap_m >= 0 && wall_merge_gap_m < 1,
          "wall_merge_gap_m must be in [0, 1) m (0: never merge)", wall_merge_gap_m);
  require(notch_split_width_m >= 0 && notch_split_width_m < 1,
          "notch_split_width_m must be in [0, 1) m (0: never cut)", notch_split_width_m);
  require(notch_min_depth_m > 0 && notch_min_depth_m < 1, "notch_min_depth_m must be in (0, 1) m",
          notch_min_depth_m);
  require(table_edge_margin_m >= 0 && table_edge_margin_m < 1,
          "table_edge_margin_m must be in [0, 1) m", table_edge_margin_m);
}

PerceptionOptions perceptionOptionsFromJson(const std::string& text, const std::string& source,
                                            PerceptionOptions base) {
  const json doc = parseJson(text, source);
  if (!doc.is_object())
    throw InputError(ExitCode::kInvalidContent, source + ": expected a JSON object of options");
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (it.key() == "format") continue;
    const NamedField* f = findField(it.key());
    if (f == nullptr) {
      throw InputError(ExitCode::kInvalidContent,
                       source + ": unknown perception option '" + it.key() + "'");
    }
    const std::string expected = assign(&base, *f, it.value());
    if (!expected.empty()) {
      throw InputError(ExitCode::kInvalidContent,
                       source + ": key '" + it.key() + "': expected " + expected);
    }
  }
  try {
    base.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kInvalidContent, source + ": " + e.what());
  }
  return base;
}

void setPerceptionOption(PerceptionOptions* options, const std::string& key,
                         const std::string& value) {
  const NamedField* f = findField(key);
  if (f == nullptr)
    throw InputError(ExitCode::kUsage, "--set: unknown perception option '" + key + "'");
  json v;
  try {
    v = json::parse(value);
  } catch (const json::exception&) {
    // parse_error, or out_of_range for a number such as 1e400 that overflows a double.
    throw InputError(ExitCode::kUsage,
                     "--set " + key + ": '" + value + "' is not a JSON value with finite numbers");
  }
  const std::string expected = assign(options, *f, v);
  if (!expected.empty())
    throw InputError(ExitCode::kUsage, "--set " + key + ": expected " + expected);
}

std::vector<std::string> perceptionOptionNames() {
  std::vector<std::string> names;
  for (const auto& f : fields()) names.emplace_back(f.name);
  return names;
}

}  // namespace tableclear::perception
