// The text of a calibration or matcher file checked before OpenCV's FileStorage parses it.
// Private to the stereo module (no OpenCV here: tests and the fuzz harness use it directly).
#pragma once

#include <string>

namespace tableclear::stereo::detail {

/// YAML (or XML) nested deeper than this is refused before OpenCV parses it: its parser recurses
/// once per level, and 100k levels overflow the stack. Our files are 2 deep.
constexpr int kMaxStorageDepth = 64;

/// Deepest nesting of YAML `text` (indentation levels, "- " entries, flow brackets outside quotes
/// and comments) or of XML (open tags). A cheap over-estimate; it stops counting past
/// kMaxStorageDepth.
int storageDepth(const std::string& text);

/// Why YAML `text` is not laid out as OpenCV's FileStorage writes a flat file, or "" when it is
/// (XML text passes: it is not checked here). The layout, line by line:
///   %YAML:1.0                          the first line
///   ---                                alone, once, before the keys
///   key: value                         at column 0; a plain scalar or a "double-quoted" one
///   key: !!opencv-matrix               then its fields, indented by exactly 3 spaces:
///      rows: 3 / cols: 3 / dt: d        scalars
///      data: [ 1., 2.,                 numbers, wrapped onto lines indented deeper than 3,
///          3. ]                        up to the closing bracket
///   # comment                          at column 0; blank lines anywhere
/// Why so strict: OpenCV's hand-written YAML parser loops for minutes on small files that stray
/// from it ("- " entries at a wrong indentation, a directive or second document after "---",
/// non-ASCII bytes among entries: fuzz/regressions/calibration/*loops*). Checking what it reads
/// against what it writes is the one rule that covers them all.
std::string yamlLayoutProblem(const std::string& text);

}  // namespace tableclear::stereo::detail
