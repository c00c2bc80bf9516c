#pragma once
/// \file cloud.hpp
/// Point clouds as perception's public face speaks them (no PCL here), and their readers: PCD
/// and PLY files, 16-bit depth PNGs, and the virtual depth camera's frames.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tableclear/core/depth_camera.hpp"

namespace tableclear::perception {

/// A point cloud, organised (an image of `height` rows of `width` points) or not (height 1).
/// Points with no return are NaN; they are kept so an organised cloud stays an image.
struct Cloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points;  ///< metres, in the frame of whoever captured it
  /// Colour of each point (r, g, b), or empty when the source had none.
  std::vector<std::array<std::uint8_t, 3>> rgb;

  bool organised() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  /// Number of points whose coordinates are all finite.
  std::size_t finiteCount() const;
};

/// At most this many points per cloud file (a 50 M point cloud is ~600 MB of binary PCD; a
/// depth camera gives ~0.3-2 M). More is kInvalidContent.
constexpr std::uint64_t kMaxCloudPoints = 50'000'000;

/// Checks a PCD (`ply` false) or PLY file's header before PCL reads it: the magic first line, the
/// required header lines (PCD: VERSION, FIELDS, SIZE, TYPE, COUNT (optional, default 1), WIDTH,
/// HEIGHT, POINTS, DATA; PLY: ply, format, element vertex N, properties, end_header), counts that
/// agree, and data that can hold them (ascii: at least one line per point; binary: points x
/// point size bytes; binary_compressed: sizes that match the header and the file).
/// \throws InputError kMalformedFile naming what is wrong, kInvalidContent for 0 points or more
///   than kMaxCloudPoints, kFileNotFound when it cannot be read.
void checkCloudFile(const std::string& path, bool ply);

/// Reads a PCD or PLY file (by extension, case-insensitive), with or without colour (fields
/// rgb or rgba), organised or not.
/// \throws InputError kFileNotFound when the file is missing or unreadable, kMalformedFile when
///   its header or data is broken, kInvalidContent when it has no x, y, z fields.
/// PCL's own console messages are silenced unless `verbose`.
Cloud readCloud(const std::string& path, bool verbose = false);

/// Reads a 16-bit single-channel depth PNG and back-projects it with `intrinsics` into an
/// organised cloud in the camera optical frame (z forward, x right, y down). Zero pixels are
/// "no return" (NaN).
/// \param[in] depth_scale_m metres per depth unit (0.001: millimetres)
/// intrinsics.width/height are taken from the image.
/// \throws InputError kFileNotFound, kMalformedFile (not a readable PNG), kInvalidContent (not
///   16-bit single channel), kUsage (bad intrinsics or scale).
Cloud readDepthPng(const std::string& path, CameraIntrinsics intrinsics,
                   double depth_scale_m = 0.001);

/// The virtual camera's frame as an organised cloud in the camera optical frame.
Cloud cloudFromDepthFrame(const DepthFrame& frame);

/// Several views of one scene fused into one unorganised cloud in the scene frame (each frame
/// moved by its camera_to_scene), for perceive() with FrameSource::kScene: the auxiliary
/// "look again" of the loop, where a second camera sees what the first could not separate.
/// Each image keeps every `decimation`-th pixel of every `decimation`-th row (as
/// PerceptionOptions::decimation does for one organised view, which an unorganised cloud no
/// longer gets); points without depth are left out. Colour is kept where every frame has it.
/// 	hrows InvalidArgument when decimation < 1.
Cloud fuseViews(const std::vector<const DepthFrame*>& frames, int decimation);

}  // namespace tableclear::perception
