// PCD and PLY headers checked before PCL reads the file: PCL 1.13's PCDReader crashes on a file
// with no header (even an empty one), and PLYReader allocates what the header claims (10^9
// vertices: gigabytes) before it finds that the data is short. Here the header is parsed by
// hand, the counts are checked against each other, against kMaxCloudPoints and against the size of
// the file, so PCL only ever sees files whose data can hold what their header says.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/perception/cloud.hpp"

namespace tableclear::perception {
namespace {

/// A header must end within this many bytes (ours are a few hundred).
constexpr std::size_t kMaxHeaderBytes = 1 << 20;

[[noreturn]] void malformed(const std::string& source, const std::string& what) {
  throw InputError(ExitCode::kMalformedFile, source + ": " + what);
}

/// The words of one header line, without a trailing '\r'.
std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// `w` as a count. \throws kMalformedFile when it is not a non-negative integer.
std::uint64_t count(const std::string& w, const std::string& source, const std::string& key) {
  if (w.empty() || w.size() > 19 ||
      !std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    malformed(source, key + ": '" + w + "' is not a count");
  }
  return std::stoull(w);
}

void checkPointCount(std::uint64_t n, const std::string& source) {
  if (n == 0) throw InputError(ExitCode::kInvalidContent, source + ": the cloud has no points");
  if (n > kMaxCloudPoints) {
    throw InputError(ExitCode::kInvalidContent,
                     source + ": " + std::to_string(n) + " points; at most " +
                         std::to_string(kMaxCloudPoints) + " points per cloud are read");
  }
}

/// The start of a cloud file (its header, at most kMaxHeaderBytes + 8) and its size.
struct CloudBytes {
  std::string path;
  std::string head;
  std::uint64_t size = 0;

  std::uint64_t left(std::size_t from) const { return from >= size ? 0 : size - from; }

  /// Number of lines from byte `from` to the end (a last line without '\n' counts), read in
  /// chunks: an ascii cloud may be larger than we want to hold twice.
  std::uint64_t lines(std::size_t from) const {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(from));
    std::uint64_t n = 0;
    char last = '\n';
    std::vector<char> buf(1 << 20);
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      const auto got = static_cast<std::size_t>(in.gcount());
      if (got == 0) break;
      n += static_cast<std::uint64_t>(
          std::count(buf.begin(), buf.begin() + static_cast<long>(got), '\n'));
      last = buf[got - 1];
    }
    return last == '\n' ? n : n + 1;
  }
};

/// The PCD header's keywords (PCL 1.13's PCDReader also takes COLUMNS for FIELDS; we do not).
const std::set<std::string> kPcdKeywords = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                            "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

const char* const kNoPcdHeader =
    "no PCD header (expected lines VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS and "
    "DATA)";

struct PcdHeader {
  std::map<std::string, std::vector<std::string>> keys;
  std::size_t data_offset = 0;
};

PcdHeader readPcdHeader(const std::string& bytes, const std::string& source) {
  PcdHeader h;
  std::size_t pos = 0;
  while (true) {
    if (pos >= bytes.size() || pos > kMaxHeaderBytes) {
      malformed(source, kNoPcdHeader);
    }
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    const std::string line = bytes.substr(pos, end - pos);
    const std::vector<std::string> w = words(line);
    pos = end + 1;
    // A line of white space only (' ', '\t', '\r', '\v') in the header is an unknown line to PCL
    // too, which then crashes (fuzz/regressions/pcd/white_space_line_*).
    if (w.empty() && !line.empty()) {
      malformed(source, h.keys.empty() ? kNoPcdHeader : "PCD header: a line of white space only");
    }
    if (w.empty() || w[0][0] == '#') continue;
    // PCL's PCDReader crashes (SEGV) on a header whose first line is not one it knows ("X", then
    // a valid header: found by fuzz/fuzz_pcd.cpp, fuzz/regressions/pcd/unknown_line_first*);
    // it also tells keywords by their first letters and splits at ' ', '\t' and '\r' only. So
    // every header line must start with one of the keywords exactly and hold no other white
    // space (\v, \f).
    if (kPcdKeywords.count(w[0]) == 0 || line.find_first_of("\v\f") != std::string::npos) {
      malformed(source, h.keys.empty() ? kNoPcdHeader
                                       : "PCD header: a line that is not VERSION, FIELDS, SIZE, "
                                         "TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA");
    }
    if (h.keys.count(w[0]) != 0) malformed(source, "PCD header: " + w[0] + " given twice");
    h.keys[w[0]] = std::vector<std::string>(w.begin() + 1, w.end());
    if (w[0] == "DATA") break;
  }
  h.data_offset = std::min(pos, bytes.size());
  return h;
}

/// PCL 1.13's PCDReader does not stop its header at DATA: it goes on reading lines, skips empty
/// ones and comments, takes any that starts with a keyword (by prefix: "COUNT 0…") as a header
/// line, and stops at the first other one. Binary data that starts so rewrites the header after
/// our checks, and PCL then crashes (a heap use after free, a SEGV: found by fuzz/fuzz_pcd.cpp,
/// fuzz/regressions/pcd/keyword_line_after_data_*). So the data must not start that way.
void checkDataStart(const std::string& bytes, std::size_t pos, const std::string& source) {
  static const char* const kPclKeywords[] = {"VERSION", "FIELDS", "COLUMNS",  "SIZE",
                                             "TYPE",    "COUNT",  "WIDTH",    "HEIGHT",
                                             "POINTS",  "DATA",   "VIEWPOINT"};
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    const std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t first = line.find_first_not_of(" \t\r\v\f");
    if (first == std::string::npos || line[first] == '#') continue;  // PCL reads on
    for (const char* keyword : kPclKeywords) {
      if (line.compare(first, std::string(keyword).size(), keyword) == 0) {
        malformed(source, std::string("the data after DATA starts with a header line (") + keyword +
                              "), which PCL would read as one");
      }
    }
    return;
  }
}

void checkPcd(const CloudBytes& file, const std::string& source) {
  const std::string& bytes = file.head;
  const PcdHeader h = readPcdHeader(bytes, source);
  checkDataStart(bytes, h.data_offset, source);
  for (const char* key : {"VERSION", "FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"}) {
    if (h.keys.count(key) == 0) malformed(source, std::string("PCD header: no ") + key + " line");
  }
  const auto& fields = h.keys.at("FIELDS");
  const auto& sizes = h.keys.at("SIZE");
  const auto& types = h.keys.at("TYPE");
  std::vector<std::string> counts(fields.size(), "1");
  if (h.keys.count("COUNT") != 0) counts = h.keys.at("COUNT");
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size()) {
    malformed(source, "PCD header: FIELDS, SIZE, TYPE and COUNT must list as many entries");
  }
  std::uint64_t point_bytes = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::uint64_t size = count(sizes[i], source, "SIZE");
    const std::uint64_t n = count(counts[i], source, "COUNT");
    if ((size != 1 && size != 2 && size != 4 && size != 8) ||
        (types[i] != "I" && types[i] != "U" && types[i] != "F") || n == 0 || n > 1u << 16) {
      malformed(source, "PCD header: field '" + fields[i] + "' has a bad SIZE, TYPE or COUNT");
    }
    point_bytes += size * n;
  }
  if (point_bytes > (1u << 20)) malformed(source, "PCD header: a point of more than 1 MiB");
  const auto one = [&](const char* key) {
    if (h.keys.at(key).size() != 1) malformed(source, std::string("PCD header: bad ") + key);
    return count(h.keys.at(key)[0], source, key);
  };
  const std::uint64_t width = one("WIDTH");
  const std::uint64_t height = one("HEIGHT");
  const std::uint64_t points = one("POINTS");
  checkPointCount(points, source);
  if (width > kMaxCloudPoints || height > kMaxCloudPoints || width * height != points) {
    malformed(source, "PCD header: WIDTH x HEIGHT is not POINTS");
  }
  const auto& data = h.keys.at("DATA");
  const std::uint64_t left = file.left(h.data_offset);
  if (data.size() == 1 && data[0] == "ascii") {
    if (file.lines(h.data_offset) < points) {
      malformed(source, "fewer data lines than the header's " + std::to_string(points) + " points");
    }
  } else if (data.size() == 1 && data[0] == "binary") {
    if (left < points * point_bytes) {
      malformed(source, "data shorter than the header's " + std::to_string(points) + " points");
    }
  } else if (data.size() == 1 && data[0] == "binary_compressed") {
    // Two uint32 (compressed size, uncompressed size), then the compressed bytes.
    if (left < 8 || bytes.size() < h.data_offset + 8)
      malformed(source, "binary_compressed data without its sizes");
    std::uint32_t sizes_le[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      for (int b = 3; b >= 0; --b) {
        sizes_le[k] =
            (sizes_le[k] << 8) | static_cast<unsigned char>(bytes[h.data_offset + 4 * k + b]);
      }
    }
    if (sizes_le[0] > left - 8 || sizes_le[1] != points * point_bytes) {
      malformed(source, "binary_compressed sizes do not match the header or the file");
    }
  } else {
    malformed(source, "PCD header: DATA must be ascii, binary or binary_compressed");
  }
}

/// Bytes of a PLY scalar type, 0 when `t` is not one.
std::uint64_t plyTypeBytes(const std::string& t) {
  static const std::map<std::string, std::uint64_t> kBytes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kBytes.find(t);
  return it == kBytes.end() ? 0 : it->second;
}

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t min_row_bytes = 0;  ///< binary: fixed properties + the count of each list
  int properties = 0;
  std::vector<std::string> uchar_names;  ///< per property: its name if uchar/uint8, else ""
};

/// PCL's PLYReader packs uchar colour properties into one `rgb` field whose slot it reserves at
/// `red` and fills at `blue`; `alpha` renames that field to `rgba`. Any other layout makes it fail
/// an assert (an abort: Debian's PCL keeps them; fuzz/regressions/ply/colour_*) or write colours
/// over other fields. So uchar colours must be `red green blue` one after another (or the
/// `diffuse_` names), and a uchar `alpha` may only follow such a triple.
void checkPlyColours(const PlyElement& vertex, const std::string& source) {
  const std::vector<std::string>& u = vertex.uchar_names;
  bool triple_seen = false;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const std::string prefix = u[i].rfind("diffuse_", 0) == 0 ? "diffuse_" : "";
    const std::string colour = u[i].substr(prefix.size());
    if (colour == "red") {
      if (i + 2 >= u.size() || u[i + 1] != prefix + "green" || u[i + 2] != prefix + "blue") {
        malformed(source, "PLY header: uchar " + u[i] + " must be followed by " + prefix +
                              "green and " + prefix + "blue");
      }
      triple_seen = true;
      i += 2;
    } else if (colour == "green" || colour == "blue") {
      malformed(source, "PLY header: uchar " + u[i] + " without " + prefix +
                            "red just before it (colours are red, green, blue in this order)");
    } else if (u[i] == "alpha" && !triple_seen) {
      malformed(source, "PLY header: uchar alpha before any red, green, blue");
    }
  }
}

/// `obj_info num_cols C` / `num_rows R` make PCL's PLYReader allocate C x R points whatever the
/// vertex count (15000 x 15000: 9 GB and counting); they must describe the vertices exactly.
struct PlyOrganised {
  std::uint64_t cols = 0, rows = 0;
  bool given = false;

  void read(const std::string& line, const std::vector<std::string>& w, const std::string& source) {
    // PCL splits the raw line and asserts that it starts with "obj_info" (an abort otherwise).
    if (line.compare(0, 8, "obj_info") != 0) {
      malformed(source, "PLY header: an obj_info line must start at its first column");
    }
    if (w.size() < 3 || (w[1] != "num_cols" && w[1] != "num_rows")) return;
    (w[1] == "num_cols" ? cols : rows) = count(w[2], source, "obj_info " + w[1]);
    given = true;
  }

  void check(std::uint64_t vertices, const std::string& source) const {
    if (given && (cols == 0 || rows == 0 || cols > kMaxCloudPoints || rows > kMaxCloudPoints ||
                  cols * rows != vertices)) {
      malformed(source, "PLY header: obj_info num_cols x num_rows (" + std::to_string(cols) +
                            " x " + std::to_string(rows) + ") is not the vertex count " +
                            std::to_string(vertices));
    }
  }
};

void addPlyProperty(const std::vector<std::string>& w, std::vector<PlyElement>* elements,
                    const std::string& source) {
  if (elements->empty()) malformed(source, "PLY header: a property before any element");
  const bool list = w.size() == 5 && w[1] == "list";
  const std::uint64_t bytes = plyTypeBytes(list ? w[2] : (w.size() == 3 ? w[1] : ""));
  if (bytes == 0 || (list && plyTypeBytes(w[3]) == 0)) {
    malformed(source, "PLY header: bad property line");
  }
  // PCL's PLY parser crashes on a list property of the vertex element (found by
  // fuzz/fuzz_ply.cpp, fuzz/regressions/ply/list_property_on_vertex*); a cloud's vertices have
  // scalar properties only.
  if (list && elements->back().name == "vertex") {
    malformed(source, "PLY header: a list property on the vertex element");
  }
  elements->back().min_row_bytes += bytes;
  ++elements->back().properties;
  const bool uchar = !list && (w[1] == "uchar" || w[1] == "uint8");
  elements->back().uchar_names.push_back(uchar ? w[2] : "");
}

void checkPly(const CloudBytes& file, const std::string& source) {
  const std::string& bytes = file.head;
  std::size_t pos = 0;
  std::vector<PlyElement> elements;
  std::string format;
  PlyOrganised organised;
  for (int line = 0;; ++line) {
    if (pos >= bytes.size() || pos > kMaxHeaderBytes) {
      malformed(source, line == 0 ? "not a PLY file (no 'ply' first line)"
                                  : "PLY header without 'end_header'");
    }
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    const std::string text = bytes.substr(pos, end - pos);
    const std::vector<std::string> w = words(text);
    pos = end + 1;
    if (line == 0) {
      if (w.size() != 1 || w[0] != "ply") malformed(source, "not a PLY file (no 'ply' first line)");
    } else if (w.empty() || w[0] == "comment") {
      continue;
    } else if (w[0] == "obj_info") {
      organised.read(text, w, source);
    } else if (w[0] == "format") {
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian")) {
        malformed(source, "PLY header: bad format line");
      }
      format = w[1];
    } else if (w[0] == "element") {
      if (w.size() != 3) malformed(source, "PLY header: bad element line");
      elements.push_back({w[1], count(w[2], source, "element " + w[1]), 0, 0, {}});
    } else if (w[0] == "property") {
      addPlyProperty(w, &elements, source);
    } else if (w[0] == "end_header") {
      break;
    } else {
      malformed(source, "PLY header: unknown line '" + w[0] + "'");
    }
  }
  if (format.empty()) malformed(source, "PLY header: no format line");
  const auto vertex = std::find_if(elements.begin(), elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) malformed(source, "PLY header: no 'element vertex N' line");
  checkPointCount(vertex->count, source);
  checkPlyColours(*vertex, source);
  organised.check(vertex->count, source);
  std::uint64_t rows = 0;
  std::uint64_t min_bytes = 0;
  for (const PlyElement& e : elements) {
    if (e.count > kMaxCloudPoints * 4) {
      malformed(source, "PLY header: element " + e.name + " has too many entries");
    }
    if (e.count > 0 && e.properties == 0) {
      malformed(source, "PLY header: element " + e.name + " has no properties");
    }
    rows += e.count;
    min_bytes += e.count * e.min_row_bytes;
  }
  if (format == "ascii" ? file.lines(pos) < rows : file.left(pos) < min_bytes) {
    malformed(source,
              "data shorter than the header says (" + std::to_string(vertex->count) + " vertices)");
  }
}

}  // namespace

void checkCloudFile(const std::string& path, bool ply) {
  CloudBytes file;
  file.path = path;
  std::error_code ec;
  file.size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(ExitCode::kFileNotFound, path + ": cannot be read");
  std::ifstream in(path, std::ios::binary);
  file.head.resize(
      static_cast<std::size_t>(std::min<std::uint64_t>(file.size, kMaxHeaderBytes + 8)));
  in.read(file.head.data(), static_cast<std::streamsize>(file.head.size()));
  file.head.resize(static_cast<std::size_t>(in.gcount()));
  if (ply) {
    checkPly(file, path);
  } else {
    checkPcd(file, path);
  }
}

}  // namespace tableclear::perception
