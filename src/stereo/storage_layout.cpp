// The text of calibration and matcher files checked before OpenCV parses it (storage_layout.hpp).

#include "storage_layout.hpp"

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tableclear::stereo::detail {
namespace {

bool isKeyStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool isKeyChar(char c) { return isKeyStart(c) || (c >= '0' && c <= '9') || c == '-'; }

/// Why `v` (after "key: ") is not a scalar as OpenCV writes one, or "". Plain scalars are words,
/// numbers or text with single spaces ("with space"); none starts with a YAML indicator.
std::string scalarProblem(std::string_view v) {
  if (v.empty()) return "a key without a value (nested maps are not read here)";
  if (v.front() == '"') {
    if (v.size() < 2 || v.back() != '"' ||
        v.substr(1, v.size() - 2).find_first_of("\"\\") != std::string_view::npos) {
      return "a quoted value must be one \"string\" without '\"' or '\\' inside";
    }
    return "";
  }
  if (std::string_view("-?:,[]{}#&*!|>'%@`").find(v.front()) != std::string_view::npos &&
      !(v.front() == '-' && v.size() > 1 && v[1] != ' ')) {
    return std::string("a value that starts with '") + v.front() + "'";
  }
  if (v.back() == ' ') return "blanks after a value";
  if (v.find(": ") != std::string_view::npos || v.find(" #") != std::string_view::npos ||
      v.find_first_of("[]{}\"") != std::string_view::npos) {
    return "a value with YAML syntax in it (':', '#', brackets or quotes)";
  }
  return "";
}

/// Why `items` (numbers between "data: [" and "]" on one line, commas between) is not a list of
/// numbers, or "".
std::string numbersProblem(std::string_view items) {
  for (const char c : items) {
    const bool ok = (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                    c == '.' || c == '+' || c == '-' || c == ',' || c == ' ';
    if (!ok) return std::string("'") + c + "' among a matrix's numbers";
  }
  return "";
}

/// The line-by-line checker of yamlLayoutProblem.
class FlatYamlLayout {
 public:
  /// Why line `number` (without its '\n' and a trailing '\r') breaks the layout, or "".
  std::string line(std::size_t number, std::string_view l) {
    const std::size_t indent = std::min(l.find_first_not_of(' '), l.size());
    if (l.find('\t') != std::string_view::npos) return "a tab (OpenCV indents with spaces)";
    if (number == 1) {  // OpenCV tells YAML from XML and JSON by it
      return l == "%YAML:1.0" || l == "%YAML 1.0" ? "" : "expected the directive %YAML:1.0 alone";
    }
    if (indent == l.size()) return "";  // blank
    if (l.find('%') != std::string_view::npos) return "a '%' (a directive) after the first line";
    if (in_data_) {
      // The lines a matrix's data wraps onto are indented deeper than its fields.
      return indent > 3 ? dataLine(l) : "a matrix's data without its closing ']'";
    }
    if (l.substr(0, 3) == "---") {
      if (l.find_first_not_of(' ', 3) != std::string_view::npos)
        return "text after \"---\" (it stands alone)";
      if (document_started_ || key_seen_) return "a second YAML document (one is expected)";
      document_started_ = true;
      return "";
    }
    if (indent == 0 && l[0] == '#') return "";
    if (indent == 3 && in_matrix_) return matrixField(l.substr(3));
    if (indent != 0) {
      return in_matrix_ ? "a matrix field indented by other than 3 spaces"
                        : "an indented line that is not a matrix field";
    }
    in_matrix_ = false;
    return topLevelKey(l);
  }

  /// Why the text ended where it did ("" when it may end there).
  std::string end() const { return in_data_ ? "a matrix's data without its closing ']'" : ""; }

 private:
  std::string topLevelKey(std::string_view l) {
    std::size_t k = 0;
    if (!isKeyStart(l[0])) return "a line that is not \"key: value\"";
    while (k < l.size() && isKeyChar(l[k])) ++k;
    if (k == l.size() || l[k] != ':') return "a line that is not \"key: value\"";
    key_seen_ = true;
    if (k + 1 == l.size()) return "a key without a value (nested maps are not read here)";
    if (l[k + 1] != ' ') return "no space after the key's ':'";
    const std::string_view value = l.substr(k + 2);
    if (value == "!!opencv-matrix") {
      in_matrix_ = true;
      return "";
    }
    return scalarProblem(value);
  }

  std::string matrixField(std::string_view f) {
    if (f.substr(0, 6) == "data: ") {
      const std::string_view rest = f.substr(6);
      if (rest.empty() || rest.front() != '[') return "a matrix's data is not a [ list ]";
      in_data_ = true;
      return dataLine(rest.substr(1));
    }
    for (const char* field : {"rows: ", "cols: ", "dt: "}) {
      const std::string_view name(field);
      if (f.substr(0, name.size()) == name) return scalarProblem(f.substr(name.size()));
    }
    return "a matrix field other than rows, cols, dt and data";
  }

  /// Numbers of a matrix's data: the rest of the line of "data: [", or a line it wraps onto.
  std::string dataLine(std::string_view l) {
    const std::size_t close = l.find(']');
    if (close != std::string_view::npos) {
      if (l.find_first_not_of(' ', close + 1) != std::string_view::npos)
        return "text after a matrix's closing ']'";
      in_data_ = false;
      in_matrix_ = false;
    }
    return numbersProblem(l.substr(0, close));
  }

  bool document_started_ = false;
  bool in_matrix_ = false;
  bool in_data_ = false;
  bool key_seen_ = false;
};

}  // namespace

int storageDepth(const std::string& text) {
  std::vector<std::size_t> indents;
  int flow = 0;
  int deepest = 0;
  std::size_t pos = 0;
  while (pos < text.size() && deepest <= kMaxStorageDepth) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::size_t i = text.find_first_not_of(' ', pos);
    if (i == std::string::npos || i > end) i = end;
    const std::size_t indent = i - pos;
    if (flow == 0 && i < end && text[i] != '#') {
      while (!indents.empty() && indents.back() >= indent) indents.pop_back();
      indents.push_back(indent);
    }
    int dashes = 0;  // "- " entries opened on this line ("- - x", also "k: - - x")
    char quote = 0;
    for (; i < end; ++i) {
      const char c = text[i];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (i == pos || text[i - 1] == ' ')) {
        break;
      } else if (c == '-' && i + 1 < end && text[i + 1] == ' ' &&
                 (i == pos || text[i - 1] == ' ')) {
        deepest = std::max(deepest, static_cast<int>(indents.size()) + ++dashes + flow);
      } else if (c == '[' || c == '{' || c == '<') {
        deepest = std::max(deepest, static_cast<int>(indents.size()) + dashes + ++flow);
      } else if ((c == ']' || c == '}' || c == '/') && flow > 0) {
        --flow;  // '/': an XML "</" or "/>" closes a tag; over-counting only errs on the safe side
      }
    }
    deepest = std::max(deepest, static_cast<int>(indents.size()) + dashes);
    pos = end + 1;
  }
  return deepest;
}

std::string yamlLayoutProblem(const std::string& text) {
  if (text.compare(0, 1, "<") == 0) return "";  // XML ("<?xml" or a first tag)
  FlatYamlLayout layout;
  std::size_t number = 1;
  for (std::size_t pos = 0; pos < text.size(); ++number) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (std::string problem = layout.line(number, l); !problem.empty())
      return "line " + std::to_string(number) + ": " + problem;
    pos = end + 1;
  }
  if (std::string problem = layout.end(); !problem.empty()) return "at the end: " + problem;
  return "";
}

}  // namespace tableclear::stereo::detail
