// Mesh file readers: Wavefront OBJ and STL (ASCII and binary).

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/core/io.hpp"
#include "tableclear/core/mesh.hpp"

namespace tableclear {
namespace {

[[noreturn]] void malformed(const std::string& what) {
  throw InputError(ExitCode::kMalformedFile, what);
}

std::string lineRef(const std::string& path, size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

/// Splits `line` at spaces and tabs.
std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// Calls `f(line_number, line)` for every line, without its end-of-line characters (LF or CRLF).
template <typename F>
void forEachLine(const std::string& text, F&& f) {
  size_t line_number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    f(++line_number, line);
    pos = end + 1;
  }
}

/// std::from_chars rather than strtod: locale-independent, and it must consume the whole token.
bool parseDouble(std::string_view token, double* value) {
  // from_chars rejects a leading '+', which some exporters write.
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

bool parseInt(std::string_view token, long long* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

/// Reads three coordinates from tokens[first..first+2]; `where` prefixes error messages.
Eigen::Vector3d parsePoint(const std::vector<std::string_view>& toks, size_t first,
                           const std::string& where) {
  if (toks.size() < first + 3) malformed(where + "expected 3 coordinates");
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    const std::string_view tok = toks[first + static_cast<size_t>(k)];
    if (!parseDouble(tok, &p[k])) {
      malformed(where + "expected a number, got \"" + std::string(tok) + "\"");
    }
    if (!std::isfinite(p[k])) {
      malformed(where + "non-finite coordinate \"" + std::string(tok) + "\"");
    }
  }
  return p;
}

TriangleMesh loadObj(const std::string& path, const std::string& text) {
  TriangleMesh mesh;
  std::vector<int> face;
  forEachLine(text, [&](size_t line_number, std::string_view line) {
    const std::vector<std::string_view> toks = tokens(line);
    if (toks.empty() || toks[0].front() == '#') return;
    const std::string where = lineRef(path, line_number);
    if (toks[0] == "v") {
      // An optional fourth (w) component is ignored: it only matters for rational curves.
      mesh.vertices.push_back(parsePoint(toks, 1, where));
    } else if (toks[0] == "f") {
      if (toks.size() < 4) malformed(where + "a face needs at least 3 vertices");
      face.clear();
      const long long count = static_cast<long long>(mesh.vertices.size());
      for (size_t k = 1; k < toks.size(); ++k) {
        // v, v/vt, v/vt/vn or v//vn: only the vertex index matters here.
        const std::string_view tok = toks[k];
        const std::string_view index_text = tok.substr(0, tok.find('/'));
        long long index = 0;
        if (!parseInt(index_text, &index) || index == 0) {
          malformed(where + "bad vertex index \"" + std::string(tok) + "\"");
        }
        // Positive indices count from 1, negative ones back from the latest vertex.
        const long long resolved = index > 0 ? index - 1 : count + index;
        if (resolved < 0 || resolved >= count) {
          malformed(where + "vertex index " + std::to_string(index) + " out of range (" +
                    std::to_string(count) + " vertices defined so far)");
        }
        face.push_back(static_cast<int>(resolved));
      }
      // Fan triangulation: exact for the convex polygons exporters write.
      for (size_t k = 1; k + 1 < face.size(); ++k) {
        mesh.triangles.emplace_back(face[0], face[k], face[k + 1]);
      }
    }
    // vt, vn, o, g, s, usemtl, mtllib, l, p, ...: nothing a collision mesh needs.
  });
  if (mesh.triangles.empty()) malformed(path + ": no triangles (no \"f\" lines)");
  return mesh;
}

/// Gathers triangle corners and merges identical ones: STL stores every triangle's corners
/// separately, but hulls and volumes want a shared-vertex mesh.
class VertexMerger {
 public:
  int add(const Eigen::Vector3d& p) {
    // + 0.0 turns -0.0 into +0.0 so the two compare equal as keys.
    const std::array<double, 3> key{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    const auto [it, inserted] = index_.emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(p);
    return it->second;
  }
  void addTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const int ia = add(a);
    const int ib = add(b);
    const int ic = add(c);
    mesh_.triangles.emplace_back(ia, ib, ic);
  }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
  std::map<std::array<double, 3>, int> index_;
};

std::uint32_t readU32(const std::string& data, size_t offset) {
  // Byte by byte: STL is little-endian whatever the host is.
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) {
    v = (v << 8) | static_cast<unsigned char>(data[offset + static_cast<size_t>(k)]);
  }
  return v;
}

float readF32(const std::string& data, size_t offset) {
  const std::uint32_t bits = readU32(data, offset);
  float f = 0.0f;
  static_assert(sizeof(f) == sizeof(bits), "IEEE single precision float expected");
  std::memcpy(&f, &bits, sizeof(f));
  return f;
}

TriangleMesh loadBinaryStl(const std::string& path, const std::string& data, size_t count) {
  VertexMerger merger;
  for (size_t t = 0; t < count; ++t) {
    // Per triangle: normal (3 floats), 3 corners (3 floats each), 2 attribute bytes.
    const size_t base = 84 + 50 * t;
    std::array<Eigen::Vector3d, 3> corner;
    for (size_t c = 0; c < 3; ++c) {
      for (size_t k = 0; k < 3; ++k) {
        const float value = readF32(data, base + 12 + 12 * c + 4 * k);
        if (!std::isfinite(value)) {
          malformed(path + ": triangle " + std::to_string(t) + ": non-finite coordinate");
        }
        corner[c][static_cast<Eigen::Index>(k)] = static_cast<double>(value);
      }
    }
    merger.addTriangle(corner[0], corner[1], corner[2]);
  }
  TriangleMesh mesh = merger.take();
  if (mesh.triangles.empty()) malformed(path + ": no triangles (binary STL with 0 facets)");
  return mesh;
}

TriangleMesh loadAsciiStl(const std::string& path, const std::string& text) {
  VertexMerger merger;
  std::vector<Eigen::Vector3d> loop;
  bool in_loop = false;
  size_t loop_line = 0;
  forEachLine(text, [&](size_t line_number, std::string_view line) {
    const std::vector<std::string_view> toks = tokens(line);
    if (toks.empty()) return;
    const std::string where = lineRef(path, line_number);
    if (toks[0] == "outer") {
      if (in_loop) malformed(where + "\"outer loop\" inside a loop");
      in_loop = true;
      loop_line = line_number;
      loop.clear();
    } else if (toks[0] == "vertex") {
      if (!in_loop) malformed(where + "\"vertex\" outside \"outer loop\"");
      loop.push_back(parsePoint(toks, 1, where));
    } else if (toks[0] == "endloop") {
      if (!in_loop) malformed(where + "\"endloop\" without \"outer loop\"");
      if (loop.size() < 3) {
        malformed(where + "a facet needs at least 3 vertices, got " + std::to_string(loop.size()));
      }
      // The format says 3; a few writers emit polygons, which a fan triangulates.
      for (size_t k = 1; k + 1 < loop.size(); ++k)
        merger.addTriangle(loop[0], loop[k], loop[k + 1]);
      in_loop = false;
    }
    // solid, facet normal, endfacet, endsolid: structure only; normals are recomputed anyway.
  });
  if (in_loop) {
    malformed(lineRef(path, loop_line) + "unexpected end of file inside this \"outer loop\"");
  }
  TriangleMesh mesh = merger.take();
  if (mesh.triangles.empty()) malformed(path + ": no triangles (no \"outer loop\" facets)");
  return mesh;
}

TriangleMesh loadStl(const std::string& path, const std::string& data) {
  // A binary STL's 80-byte header may itself begin with "solid", so the size check comes first:
  // 84 + 50 bytes per facet is too exact to match an ASCII file by accident.
  if (data.size() >= 84) {
    const std::uint64_t count = readU32(data, 80);
    if (data.size() == 84 + 50 * count) return loadBinaryStl(path, data, count);
  }
  const size_t first = data.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && data.compare(first, 5, "solid") == 0) {
    return loadAsciiStl(path, data);
  }
  if (data.size() < 84) {
    malformed(path + ": truncated STL (" + std::to_string(data.size()) +
              " bytes, less than the 84-byte binary header)");
  }
  const std::uint64_t count = readU32(data, 80);
  malformed(path + ": truncated or corrupt binary STL (header says " + std::to_string(count) +
            " facets = " + std::to_string(84 + 50 * count) + " bytes, file has " +
            std::to_string(data.size()) + ")");
}

}  // namespace

TriangleMesh loadMesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj" && ext != ".stl") {
    throw InputError(ExitCode::kInvalidContent,
                     path + ": unsupported mesh format \"" + ext + "\" (expected .obj or .stl)");
  }
  const std::string data = readTextFile(path);
  return ext == ".obj" ? loadObj(path, data) : loadStl(path, data);
}

}  // namespace tableclear
