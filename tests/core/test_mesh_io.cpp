// loadMesh: OBJ and STL (ASCII and binary) files written here load with the right vertices,
// triangles, bounds and volume; malformed files are rejected with the file and, for text formats,
// the line.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tableclear/core/error.hpp"
#include "tableclear/core/mesh.hpp"
#include "temp_dir.hpp"

namespace tableclear {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

std::string writeFile(const TempDir& dir, const std::string& name, const std::string& data) {
  const std::string path = dir.file(name);
  std::ofstream out(path, std::ios::binary);
  out << data;
  EXPECT_TRUE(out.good()) << path;
  return path;
}

/// The corners of an axis-aligned box [lo, hi], indexed by bits (x = bit 0, y = 1, z = 2).
Eigen::Vector3d corner(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int bits) {
  return {bits & 1 ? hi.x() : lo.x(), bits & 2 ? hi.y() : lo.y(), bits & 4 ? hi.z() : lo.z()};
}

/// The 6 outward-facing (counter-clockwise from outside) quads of a box, as corner bit sets.
const int kBoxQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

void expectBounds(const TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::AlignedBox3d box = mesh.bounds();
  EXPECT_LE((box.min() - lo).cwiseAbs().maxCoeff(), 1e-6) << box.min().transpose();
  EXPECT_LE((box.max() - hi).cwiseAbs().maxCoeff(), 1e-6) << box.max().transpose();
}

/// Every triangle index is in range and no triangle repeats a vertex.
void expectWellIndexed(const TriangleMesh& mesh) {
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(static_cast<size_t>(t[k]), mesh.vertices.size());
    }
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) << t.transpose();
  }
}

ExitCode codeOf(const std::string& path, std::string* message) {
  try {
    loadMesh(path);
  } catch (const InputError& e) {
    *message = e.what();
    return e.code();
  }
  ADD_FAILURE() << "accepted " << path;
  return ExitCode::kOk;
}

TEST(MeshIo, ObjCubeWithQuadsAndEveryIndexForm) {
  TempDir dir;
  // Box [-1,1] x [0,3] x [0.5,4.5]; faces use v, v/vt, v/vt/vn, v//vn and negative indices, and
  // the file has the usual clutter (comments, groups, normals, CRLF line ends) to skip.
  const Eigen::Vector3d lo(-1, 0, 0.5);
  const Eigen::Vector3d hi(1, 3, 4.5);
  std::string obj = "# cube\r\nmtllib cube.mtl\r\no cube\r\n";
  for (int b = 0; b < 8; ++b) {
    const Eigen::Vector3d c = corner(lo, hi, b);
    obj += "v " + std::to_string(c.x()) + " " + std::to_string(c.y()) + "\t" +
           std::to_string(c.z()) + "\r\n";
  }
  obj += "vt 0 0\nvt 1 0\nvn 0 0 1\ng faces\ns off\nusemtl wood\n";
  const char* forms[6] = {"%d", "%d/1", "%d/2/1", "%d//1", "neg", "%d"};
  for (int q = 0; q < 6; ++q) {
    std::string line = "f";
    for (int k = 0; k < 4; ++k) {
      const int one_based = kBoxQuads[q][k] + 1;
      char token[32];
      if (std::strcmp(forms[q], "neg") == 0) {
        std::snprintf(token, sizeof(token), "%d", one_based - 9);  // -8 is the first vertex
      } else {
        std::snprintf(token, sizeof(token), forms[q], one_based);
      }
      line += std::string(" ") + token;
    }
    obj += line + "\n";
  }
  const TriangleMesh mesh = loadMesh(writeFile(dir, "cube.obj", obj));
  EXPECT_EQ(mesh.vertices.size(), 8u);
  ASSERT_EQ(mesh.triangles.size(), 12u);
  expectWellIndexed(mesh);
  expectBounds(mesh, lo, hi);
  // Positive volume: the winding survived fan triangulation and index resolution.
  EXPECT_NEAR(mesh.volume(), 2.0 * 3.0 * 4.0, 1e-9);

  // Upper-case extension, and a pentagon fanned into 3 triangles.
  const TriangleMesh pentagon = loadMesh(
      writeFile(dir, "PENT.OBJ", "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf 1 2 3 4 5\n"));
  ASSERT_EQ(pentagon.triangles.size(), 3u);
  EXPECT_EQ(pentagon.triangles[2], Eigen::Vector3i(0, 3, 4));
}

TEST(MeshIo, MalformedObjNamesTheLine) {
  TempDir dir;
  const std::string header = "# tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case {
    const char* body;
    const char* expect;  // after "PATH:"
  };
  const Case cases[] = {
      {"f 1 2 4\n", "5: vertex index 4 out of range (3 vertices"},
      {"f 1 2 -4\n", "5: vertex index -4 out of range"},
      {"f 1 2 0\n", "5: bad vertex index \"0\""},
      {"f 1 2\n", "5: a face needs at least 3 vertices"},
      {"f 1 2 x/1\n", "5: bad vertex index \"x/1\""},
      {"f 1 2 3\nv 1 zero 2\n", "6: expected a number, got \"zero\""},
      {"v 1 2\n", "5: expected 3 coordinates"},
      {"v nan 0 0\nf 1 2 3\n", "5: non-finite coordinate"},
      {"v 1e999 0 0\nf 1 2 3\n", "5: expected a number, got \"1e999\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    const std::string path = writeFile(dir, "bad.obj", header + c.body);
    std::string message;
    EXPECT_EQ(codeOf(path, &message), ExitCode::kMalformedFile);
    EXPECT_EQ(message.rfind(path + ":" + c.expect, 0), 0u) << message;
  }
  std::string message;
  EXPECT_EQ(codeOf(writeFile(dir, "empty.obj", header), &message), ExitCode::kMalformedFile);
  EXPECT_NE(message.find("no triangles"), std::string::npos) << message;
}

std::string asciiStlBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::string stl = "solid box\n";
  for (const auto& quad : kBoxQuads) {
    const int tris[2][3] = {{quad[0], quad[1], quad[2]}, {quad[0], quad[2], quad[3]}};
    for (const auto& t : tris) {
      stl += "  facet normal 0 0 0\n    outer loop\n";
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d c = corner(lo, hi, t[k]);
        char line[128];
        std::snprintf(line, sizeof(line), "      vertex %.9g %.9g %.9g\n", c.x(), c.y(), c.z());
        stl += line;
      }
      stl += "    endloop\n  endfacet\n";
    }
  }
  return stl + "endsolid box\n";
}

void putU32(std::string* out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out->push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}

void putF32(std::string* out, float f) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof(bits));
  putU32(out, bits);
}

std::string binaryStlBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         const std::string& header_text) {
  std::string stl = header_text;
  stl.resize(80, ' ');
  putU32(&stl, 12);
  for (const auto& quad : kBoxQuads) {
    const int tris[2][3] = {{quad[0], quad[1], quad[2]}, {quad[0], quad[2], quad[3]}};
    for (const auto& t : tris) {
      for (int k = 0; k < 3; ++k) putF32(&stl, 0.0f);  // normal: readers recompute it
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d c = corner(lo, hi, t[k]);
        for (int d = 0; d < 3; ++d) putF32(&stl, static_cast<float>(c[d]));
      }
      stl += std::string(2, '\0');  // attribute byte count
    }
  }
  return stl;
}

TEST(MeshIo, AsciiStlMergesCorners) {
  TempDir dir;
  const Eigen::Vector3d lo(0.25, -0.5, 0.0);
  const Eigen::Vector3d hi(0.75, 0.5, 0.125);
  const TriangleMesh mesh = loadMesh(writeFile(dir, "box.stl", asciiStlBox(lo, hi)));
  EXPECT_EQ(mesh.vertices.size(), 8u);  // 36 corners in the file, 8 distinct
  ASSERT_EQ(mesh.triangles.size(), 12u);
  expectWellIndexed(mesh);
  expectBounds(mesh, lo, hi);
  EXPECT_NEAR(mesh.volume(), 0.5 * 1.0 * 0.125, 1e-9);
}

TEST(MeshIo, BinaryStlEvenWithSolidInItsHeader) {
  TempDir dir;
  const Eigen::Vector3d lo(-0.5, -0.25, 0.0);
  const Eigen::Vector3d hi(0.5, 0.25, 1.0);
  for (const std::string header : {"binary box", "solid box exported by a careless tool"}) {
    SCOPED_TRACE(header);
    const std::string data = binaryStlBox(lo, hi, header);
    ASSERT_EQ(data.size(), 84u + 50u * 12u);
    const TriangleMesh mesh = loadMesh(writeFile(dir, "box.stl", data));
    EXPECT_EQ(mesh.vertices.size(), 8u);
    ASSERT_EQ(mesh.triangles.size(), 12u);
    expectWellIndexed(mesh);
    expectBounds(mesh, lo, hi);
    EXPECT_NEAR(mesh.volume(), 0.5, 1e-6);
  }
}

TEST(MeshIo, MalformedStl) {
  TempDir dir;
  std::string message;
  const Eigen::Vector3d lo(0, 0, 0);
  const Eigen::Vector3d hi(1, 1, 1);

  const std::string binary = binaryStlBox(lo, hi, "binary");
  const std::string cut = writeFile(dir, "cut.stl", binary.substr(0, binary.size() - 10));
  EXPECT_EQ(codeOf(cut, &message), ExitCode::kMalformedFile);
  EXPECT_NE(message.find(cut + ": truncated"), std::string::npos) << message;

  const std::string tiny = writeFile(dir, "tiny.stl", "abc");
  EXPECT_EQ(codeOf(tiny, &message), ExitCode::kMalformedFile);
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;

  std::string zero = binary.substr(0, 84);
  zero[80] = zero[81] = zero[82] = zero[83] = '\0';
  EXPECT_EQ(codeOf(writeFile(dir, "zero.stl", zero), &message), ExitCode::kMalformedFile);
  EXPECT_NE(message.find("no triangles"), std::string::npos) << message;

  // Poison the x of triangle 0's first corner (after the 84-byte header and 12-byte normal).
  std::string nan_corner = binary.substr(0, 84 + 12);
  putF32(&nan_corner, std::nanf(""));
  nan_corner += binary.substr(nan_corner.size());
  ASSERT_EQ(nan_corner.size(), binary.size());
  EXPECT_EQ(codeOf(writeFile(dir, "nan.stl", nan_corner), &message), ExitCode::kMalformedFile);
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;

  const std::string ascii = asciiStlBox(lo, hi);
  const std::string open_loop = writeFile(dir, "open.stl", ascii.substr(0, ascii.find("endloop")));
  EXPECT_EQ(codeOf(open_loop, &message), ExitCode::kMalformedFile);
  EXPECT_EQ(message.rfind(open_loop + ":3: unexpected end of file", 0), 0u) << message;

  const std::string bad_number =
      writeFile(dir, "word.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n");
  EXPECT_EQ(codeOf(bad_number, &message), ExitCode::kMalformedFile);
  EXPECT_EQ(message.rfind(bad_number + ":4: expected a number", 0), 0u) << message;

  const std::string two =
      writeFile(dir, "two.stl", "solid x\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n");
  EXPECT_EQ(codeOf(two, &message), ExitCode::kMalformedFile);
  EXPECT_EQ(message.rfind(two + ":5: a facet needs at least 3 vertices", 0), 0u) << message;

  EXPECT_EQ(codeOf(writeFile(dir, "empty.stl", "solid nothing\nendsolid nothing\n"), &message),
            ExitCode::kMalformedFile);
  EXPECT_NE(message.find("no triangles"), std::string::npos) << message;
}

TEST(MeshIo, MissingFileAndUnknownFormat) {
  TempDir dir;
  std::string message;
  EXPECT_EQ(codeOf(dir.file("absent.obj"), &message), ExitCode::kFileNotFound);
  EXPECT_NE(message.find(dir.file("absent.obj")), std::string::npos) << message;
  EXPECT_EQ(codeOf(writeFile(dir, "cloud.ply", "ply\n"), &message), ExitCode::kInvalidContent);
  EXPECT_NE(message.find(".ply"), std::string::npos) << message;
  EXPECT_EQ(codeOf(writeFile(dir, "noext", "v 0 0 0\n"), &message), ExitCode::kInvalidContent);
}

}  // namespace
}  // namespace tableclear
