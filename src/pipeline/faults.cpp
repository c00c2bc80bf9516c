#include "tableclear/pipeline/faults.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>

#include "tableclear/core/error.hpp"
#include "tableclear/core/splitmix.hpp"
#include "tableclear/pipeline/loop_options.hpp"

namespace tableclear::pipeline {
namespace {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// A uniform number in [0, 1) from (seed, kind, index).
double uniform(std::uint32_t seed, const char* kind, std::uint64_t index) {
  const std::uint64_t h = splitmix64(splitmix64(fnv1a(kind) ^ seed) ^ index);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

/// A unit vector uniform on the sphere from two uniforms.
Eigen::Vector3d unitVector(double u, double v) {
  const double z = 2.0 * u - 1.0;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * M_PI * v;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

void requireProbability(double p, const char* field) {
  if (!(p >= 0.0 && p <= 1.0))
    throw InvalidArgument(std::string("FaultOptions::") + field + " must be in [0, 1], got " +
                          std::to_string(p));
}

double number(const std::string& text, const std::string& part) {
  std::size_t used = 0;
  double v = std::numeric_limits<double>::quiet_NaN();
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    throw InvalidArgument("fault spec: '" + part + "': '" + text + "' is not a number");
  return v;
}

void applyPart(const std::string& part, FaultOptions& f) {
  const std::size_t eq = part.find('=');
  if (eq == std::string::npos)
    throw InvalidArgument("fault spec: '" + part + "' is not NAME=VALUE");
  const std::string name = part.substr(0, eq);
  const std::string value = part.substr(eq + 1);
  if (name == "camera") {
    const std::size_t comma = value.find(',');
    if (comma == std::string::npos)
      throw InvalidArgument("fault spec: camera=METRES,DEGREES expected, got '" + part + "'");
    f.camera_offset_m = number(value.substr(0, comma), part);
    f.camera_offset_deg = number(value.substr(comma + 1), part);
  } else if (name == "depth") {
    f.depth_noise_scale = number(value, part);
  } else if (name == "drop") {
    f.drop_probability = number(value, part);
  } else if (name == "slip") {
    f.slip_probability = number(value, part);
  } else if (name == "stall") {
    f.stall_probability = number(value, part);
  } else if (name == "ik_timeout") {
    f.ik_timeout_probability = number(value, part);
  } else {
    throw InvalidArgument("fault spec: unknown fault '" + name +
                          "' (expected camera, depth, drop, slip, stall, ik_timeout)");
  }
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

bool FaultOptions::any() const {
  return camera_offset_m > 0 || camera_offset_deg > 0 || depth_noise_scale != 1.0 ||
         drop_probability > 0 || slip_probability > 0 || stall_probability > 0 ||
         ik_timeout_probability > 0;
}

void FaultOptions::validate() const {
  if (!(camera_offset_m >= 0.0 && camera_offset_m <= 1.0))
    throw InvalidArgument("FaultOptions::camera_offset_m must be in [0, 1] m, got " +
                          std::to_string(camera_offset_m));
  if (!(camera_offset_deg >= 0.0 && camera_offset_deg <= 90.0))
    throw InvalidArgument("FaultOptions::camera_offset_deg must be in [0, 90], got " +
                          std::to_string(camera_offset_deg));
  if (!(depth_noise_scale >= 1.0 && depth_noise_scale <= 100.0))
    throw InvalidArgument("FaultOptions::depth_noise_scale must be in [1, 100], got " +
                          std::to_string(depth_noise_scale));
  requireProbability(drop_probability, "drop_probability");
  requireProbability(slip_probability, "slip_probability");
  requireProbability(stall_probability, "stall_probability");
  requireProbability(ik_timeout_probability, "ik_timeout_probability");
}

FaultOptions FaultOptions::defaults() {
  FaultOptions f;
  f.camera_offset_m = 0.01;
  f.camera_offset_deg = 1.0;
  f.depth_noise_scale = 2.0;
  f.drop_probability = 0.1;
  f.slip_probability = 0.2;
  f.stall_probability = 0.2;
  f.ik_timeout_probability = 0.05;
  return f;
}

FaultOptions parseFaultSpec(const std::string& text) {
  if (text == "none" || text.empty()) return {};
  if (text == "default") return FaultOptions::defaults();
  FaultOptions f;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(';', start);
    if (end == std::string::npos) end = text.size();
    const std::string part = text.substr(start, end - start);
    if (!part.empty()) applyPart(part, f);
    start = end + 1;
  }
  f.validate();
  return f;
}

std::string faultSpec(const FaultOptions& f) {
  std::vector<std::string> parts;
  if (f.camera_offset_m > 0 || f.camera_offset_deg > 0)
    parts.push_back("camera=" + fmt(f.camera_offset_m) + "," + fmt(f.camera_offset_deg));
  if (f.depth_noise_scale != 1.0) parts.push_back("depth=" + fmt(f.depth_noise_scale));
  if (f.drop_probability > 0) parts.push_back("drop=" + fmt(f.drop_probability));
  if (f.slip_probability > 0) parts.push_back("slip=" + fmt(f.slip_probability));
  if (f.stall_probability > 0) parts.push_back("stall=" + fmt(f.stall_probability));
  if (f.ik_timeout_probability > 0) parts.push_back("ik_timeout=" + fmt(f.ik_timeout_probability));
  if (parts.empty()) return "none";
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : ";") + p;
  return out;
}

bool faultFires(std::uint32_t seed, const char* kind, std::uint64_t index, double p) {
  if (p <= 0.0) return false;
  return uniform(seed, kind, index) < p;
}

Pose faultyCameraPose(const Pose& camera_to_scene, const FaultOptions& f) {
  if (f.camera_offset_m <= 0 && f.camera_offset_deg <= 0) return camera_to_scene;
  const Eigen::Vector3d shift_dir =
      unitVector(uniform(f.seed, "camera", 0), uniform(f.seed, "camera", 1));
  const Eigen::Vector3d axis =
      unitVector(uniform(f.seed, "camera", 2), uniform(f.seed, "camera", 3));
  const double shift_m = f.camera_offset_m * uniform(f.seed, "camera", 4);
  const double angle_rad = f.camera_offset_deg * M_PI / 180.0 * uniform(f.seed, "camera", 5);
  Pose reported = camera_to_scene;
  reported.translation() += shift_m * shift_dir;
  reported.linear() =
      Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix() * camera_to_scene.linear();
  return reported;
}

DepthNoiseOptions faultyNoise(DepthNoiseOptions noise, const FaultOptions& f) {
  noise.sigma_base_m *= f.depth_noise_scale;
  noise.sigma_quadratic *= f.depth_noise_scale;
  return noise;
}

void dropFrame(DepthFrame& frame) {
  std::fill(frame.depth_m.begin(), frame.depth_m.end(), std::numeric_limits<float>::quiet_NaN());
}

void applyLoopFaults(LoopOptions& options, const FaultOptions& faults) {
  options.ik_timeout_probability = faults.ik_timeout_probability;
  options.fault_seed = faults.seed;
}

std::uint32_t runFaultSeed(std::uint32_t seed, const std::string& run_name) {
  return static_cast<std::uint32_t>(splitmix64(fnv1a(run_name) ^ seed) & 0xFFFFFFFFu);
}

}  // namespace tableclear::pipeline
