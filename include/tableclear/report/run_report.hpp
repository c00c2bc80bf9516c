#pragma once
/// \file run_report.hpp
/// The report of one closed-loop run as a single self-contained HTML page (`tableclear run
/// --report` writes DIR/report.html): every image is embedded (PNG/JPEG data URIs, inline
/// SVG), nothing is fetched from a network, and the page runs no code but a few lines that
/// check the images decoded.
///
/// Contents: the summary (tableclear-run/1's numbers); the initial plan against the actions
/// executed; a stacked-bar chart of the time per stage and iteration (thesis Fig. 7.7); then
/// per iteration (`<section id="iteration-K" class="iteration">`) the camera's colour image
/// before the observation, the perceived objects (their top points coloured per object), the
/// state's top view (top_view.hpp), the plan found, the backtracks, the action executed and
/// what physics made of it, and the stage times.
///
/// Use: construct with the scene, call addCameraImage() before the loop and after each
/// iteration (an image is paired with the next iteration), addIteration() from
/// LoopOptions::on_iteration, setResult() after the loop, then html() / writeHtml().

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tableclear/core/error.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/trace.hpp"
#include "tableclear/report/top_view.hpp"
#include "tableclear/sim/world.hpp"

namespace tableclear::report {

struct RunReportOptions {
  /// Camera images are shrunk (never enlarged) to at most this width, px, before encoding.
  int camera_max_width_px = 480;
  /// true: camera images as JPEG (a few kB each; photos of shaded scenes compress badly as
  /// PNG); false: PNG.
  bool camera_jpeg = true;
  int jpeg_quality = 85;  ///< 1..100
  /// State views per iteration (top_view.hpp; ids get the prefix "itK-").
  TopViewOptions state_view{1200.0, 640, 0.05, true, ""};
  /// Side of the picture of the perceived objects, px.
  int segmentation_side_px = 360;
  /// State generation used to draw push lengths and grasps of each iteration's objects (the
  /// facts drawn are the record's own: the loop's rung, ik flags and goal).
  geometry::StateOptions state;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

/// Everything the report shows of one iteration, already rendered.
struct IterationSection {
  int iteration = 0;
  std::string camera_data_uri;        ///< empty when no image was given
  std::string action_data_uri;        ///< the arm during the action; empty when none was given
  std::string segmentation_data_uri;  ///< PNG of the perceived objects
  std::string state_svg;              ///< inline SVG
  pipeline::StageTimes times;
  std::string html;  ///< the rest: plan, backtracks, action, outcome
};

class RunReport {
 public:
  /// \param[in] scene the scene the run starts from (name, table outline for the views)
  /// \throws InvalidArgument for invalid options
  explicit RunReport(const Scene& scene, RunReportOptions options = {});

  /// The camera's view now: shown with the next iteration added (before its observation),
  /// and the last one as the table at the end.
  void addCameraImage(const sim::RgbImage& image);
  /// One loop iteration (call from LoopOptions::on_iteration). Renders its views at once.
  void addIteration(const pipeline::IterationRecord& record);
  /// The camera's image during the last added iteration's action (the arm at work; from
  /// pipeline::SimEnvironment::lastActionImage()). Before any iteration it is ignored.
  void addActionImage(const sim::RgbImage& image);
  /// The run's outcome and how it was set up (summary, initial plan vs executed).
  void setResult(const pipeline::RunResult& run, const pipeline::RunInfo& info);

  const std::vector<IterationSection>& iterations() const { return sections_; }
  /// The whole page.
  std::string html() const;
  /// Writes html() atomically (core/io.hpp). \throws InputError kOutputError.
  void writeHtml(const std::string& path) const;

 private:
  Scene scene_;
  RunReportOptions options_;
  std::string pending_camera_;  ///< data URI of the last image, not yet paired
  std::string initial_camera_;
  std::vector<IterationSection> sections_;
  std::vector<std::string> executed_;      ///< per iteration: action text and outcome
  std::vector<std::string> initial_plan_;  ///< the first iteration's plan
  bool have_result_ = false;
  pipeline::RunResult run_;  ///< without records (copied without them)
  pipeline::RunInfo info_;
};

/// PNG (or JPEG, quality 1..100) bytes of an RGB image shrunk to at most max_width px wide.
/// \throws InvalidArgument for an empty or inconsistent image.
std::vector<std::uint8_t> encodeRgb(const sim::RgbImage& image, int max_width, bool jpeg = false,
                                    int jpeg_quality = 85);

/// A top view of perceived objects: each object's top points in its own colour, its footprint
/// outlined and its name; the table outline when given. PNG bytes, at most side_px a side.
std::vector<std::uint8_t> renderObjectsPng(const std::vector<ObjectModel>& objects,
                                           const std::vector<Eigen::Vector2d>& table_outline,
                                           int side_px);

/// "data:MIME;base64,…".
std::string dataUri(const std::string& mime, const std::vector<std::uint8_t>& bytes);

}  // namespace tableclear::report
