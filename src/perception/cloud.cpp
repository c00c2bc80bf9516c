// Cloud readers: PCL for PCD/PLY, OpenCV for depth PNGs. The only file that includes PCL's I/O.

#include "tableclear/perception/cloud.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tableclear/core/error.hpp"
#include "tableclear/perception/perceive.hpp"

namespace tableclear::perception {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void requireReadable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(ExitCode::kFileNotFound, path + ": no such file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(ExitCode::kFileNotFound, path + ": cannot be read");
}

bool hasField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == name; });
}

}  // namespace

std::size_t Cloud::finiteCount() const {
  return static_cast<std::size_t>(
      std::count_if(points.begin(), points.end(), [](const Eigen::Vector3f& p) {
        return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
      }));
}

Cloud readCloud(const std::string& path, bool verbose) {
  if (!verbose) pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  requireReadable(path);
  const std::string ext = lowerExtension(path);
  if (ext != ".pcd" && ext != ".ply") {
    throw InputError(ExitCode::kUsage,
                     path + ": unknown cloud format '" + ext + "' (expected .pcd, .ply or .png)");
  }
  checkCloudFile(path, ext == ".ply");  // before PCL: it crashes or over-allocates on bad headers
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  try {
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    if (ext == ".pcd") {
      pcl::PCDReader reader;
      int version = 0;
      rc = reader.read(path, blob, origin, orientation, version);
    } else {
      pcl::PLYReader reader;
      int version = 0;
      rc = reader.read(path, blob, origin, orientation, version);
    }
  } catch (const std::exception& e) {
    throw InputError(ExitCode::kMalformedFile,
                     path + ": not a valid " + ext.substr(1) + " file (" + e.what() + ")");
  }
  if (rc < 0) {
    throw InputError(ExitCode::kMalformedFile,
                     path + ": not a valid " + ext.substr(1) + " file (header or data unreadable)");
  }
  for (const char* f : {"x", "y", "z"}) {
    if (!hasField(blob, f)) {
      throw InputError(ExitCode::kInvalidContent, path + ": the cloud has no '" + f + "' field");
    }
  }
  const std::size_t n =
      static_cast<std::size_t>(blob.width) * static_cast<std::size_t>(blob.height);
  if (blob.data.size() < n * blob.point_step) {
    throw InputError(ExitCode::kMalformedFile, path + ": data shorter than the header says");
  }
  // fromPCLPointCloud2 dereferences the first point (UBSan: a null reference) when there is none.
  if (n == 0) throw InputError(ExitCode::kInvalidContent, path + ": the cloud has no points");

  Cloud cloud;
  cloud.width = static_cast<int>(blob.width);
  cloud.height = static_cast<int>(blob.height);
  const bool colour = hasField(blob, "rgb") || hasField(blob, "rgba");
  if (colour) {
    pcl::PointCloud<pcl::PointXYZRGBA> pc;
    pcl::fromPCLPointCloud2(blob, pc);
    cloud.points.reserve(pc.size());
    cloud.rgb.reserve(pc.size());
    for (const auto& p : pc) {
      cloud.points.emplace_back(p.x, p.y, p.z);
      cloud.rgb.push_back({p.r, p.g, p.b});
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> pc;
    pcl::fromPCLPointCloud2(blob, pc);
    cloud.points.reserve(pc.size());
    for (const auto& p : pc) cloud.points.emplace_back(p.x, p.y, p.z);
  }
  if (cloud.points.size() != n) {
    cloud.width = static_cast<int>(cloud.points.size());
    cloud.height = 1;
  }
  return cloud;
}

Cloud readDepthPng(const std::string& path, CameraIntrinsics intrinsics, double depth_scale_m) {
  if (!(depth_scale_m > 0 && depth_scale_m < 1e3)) {
    throw InputError(ExitCode::kUsage, "depth scale must be in (0, 1000) m per unit, got " +
                                           std::to_string(depth_scale_m));
  }
  requireReadable(path);
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError(ExitCode::kMalformedFile, path + ": not a readable image (" + e.what() + ")");
  }
  if (image.empty())
    throw InputError(ExitCode::kMalformedFile, path + ": not a readable PNG image");
  if (image.depth() != CV_16U || image.channels() != 1) {
    throw InputError(ExitCode::kInvalidContent,
                     path + ": a depth image must be 16-bit single channel, got " +
                         std::to_string(image.channels()) + " channel(s) of " +
                         std::to_string(8 * image.elemSize1()) + " bits");
  }
  intrinsics.width = image.cols;
  intrinsics.height = image.rows;
  try {
    intrinsics.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(ExitCode::kUsage, std::string("intrinsics: ") + e.what());
  }
  Cloud cloud;
  cloud.width = image.cols;
  cloud.height = image.rows;
  cloud.points.reserve(static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<std::uint16_t>(v);
    for (int u = 0; u < image.cols; ++u) {
      if (row[u] == 0) {
        cloud.points.emplace_back(kNaN, kNaN, kNaN);
        continue;
      }
      const double z = row[u] * depth_scale_m;
      cloud.points.emplace_back(static_cast<float>((u - intrinsics.cx) / intrinsics.fx * z),
                                static_cast<float>((v - intrinsics.cy) / intrinsics.fy * z),
                                static_cast<float>(z));
    }
  }
  return cloud;
}

Cloud cloudFromDepthFrame(const DepthFrame& frame) {
  Cloud cloud;
  cloud.width = frame.intrinsics.width;
  cloud.height = frame.intrinsics.height;
  cloud.points = frame.points(false);
  if (frame.rgb.size() == 3 * cloud.points.size()) {
    cloud.rgb.resize(cloud.points.size());
    for (std::size_t i = 0; i < cloud.rgb.size(); ++i) {
      cloud.rgb[i] = {frame.rgb[3 * i], frame.rgb[3 * i + 1], frame.rgb[3 * i + 2]};
    }
  }
  return cloud;
}

Cloud fuseViews(const std::vector<const DepthFrame*>& frames, int decimation) {
  if (decimation < 1) {
    throw InvalidArgument("fuseViews: decimation must be >= 1, got " + std::to_string(decimation));
  }
  const bool colour = !frames.empty() && std::all_of(frames.begin(), frames.end(), [](auto* f) {
    return f->rgb.size() == 3 * f->depth_m.size();
  });
  Cloud cloud;
  for (const DepthFrame* f : frames) {
    const int w = f->intrinsics.width, h = f->intrinsics.height;
    for (int v = 0; v < h; v += decimation) {
      for (int u = 0; u < w; u += decimation) {
        const Eigen::Vector3f p = f->pointInCamera(u, v);
        if (!p.allFinite()) continue;
        cloud.points.push_back((f->camera_to_scene * p.cast<double>()).cast<float>());
        if (colour) {
          const std::size_t k = 3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
                                     static_cast<std::size_t>(u));
          cloud.rgb.push_back({f->rgb[k], f->rgb[k + 1], f->rgb[k + 2]});
        }
      }
    }
  }
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

void writeLabelledCloud(const std::string& path, const PerceptionResult& result) {
  pcl::PointCloud<pcl::PointXYZRGBL> out;
  out.reserve(result.labelled_points.size());
  for (std::size_t i = 0; i < result.labelled_points.size(); ++i) {
    pcl::PointXYZRGBL p;
    p.getVector3fMap() = result.labelled_points[i];
    const int label = result.labels[i];
    p.label = static_cast<std::uint32_t>(label);
    // Grey for "none", light grey for the table, a hue per object.
    if (label == kLabelNone) {
      p.r = p.g = p.b = 90;
    } else if (label == kLabelTable) {
      p.r = p.g = p.b = 200;
    } else {
      const int k = label - kLabelFirstObject;
      p.r = static_cast<std::uint8_t>(80 + (k * 97) % 176);
      p.g = static_cast<std::uint8_t>(80 + (k * 53 + 120) % 176);
      p.b = static_cast<std::uint8_t>(80 + (k * 151 + 40) % 176);
    }
    out.push_back(p);
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  const std::filesystem::path target(path);
  const std::filesystem::path tmp =
      target.parent_path() / ("." + target.filename().string() + ".tmp");
  int rc = -1;
  try {
    rc = out.empty() ? -1 : pcl::io::savePCDFileBinary(tmp.string(), out);
  } catch (const std::exception&) {
    rc = -1;
  }
  std::error_code ec;
  if (out.empty()) {
    // PCL refuses to write an empty cloud: write its header alone.
    std::ofstream f(tmp, std::ios::binary);
    f << pcl::PCDWriter::generateHeader(out, 0) << "DATA ascii\n";
    rc = f.good() ? 0 : -1;
  }
  if (rc < 0) {
    std::filesystem::remove(tmp, ec);
    throw InputError(ExitCode::kOutputError, path + ": cannot write the labelled cloud");
  }
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(ExitCode::kOutputError,
                     path + ": cannot write the labelled cloud (" + ec.message() + ")");
  }
}

}  // namespace tableclear::perception
