#include "tableclear/report/experiment_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/json_reader.hpp"
#include "report/xml.hpp"
#include "tableclear/core/designed_scenes.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::report {
namespace {

struct Stat {
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (n − 1), as the thesis's Table 7.1
  std::size_t n = 0;
};

Stat stat(const std::vector<double>& v) {
  Stat s;
  s.n = v.size();
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

std::string pm(const Stat& s, int digits = 1) {
  if (s.n == 0) return "–";
  return fmt::format("{:.{}f} ± {:.{}f}", s.mean, digits, s.std, digits);
}

/// Everything the tables and plots need for one (object count, strategy) cell.
struct Cell {
  int runs = 0;
  int cleared = 0;
  int grasps = 0;
  int failed_grasps = 0;
  int fell_off = 0;
  int objects = 0;  ///< in the scenes at the start, all runs
  int success = 0;  ///< cleared with every object in the bin (none fell off the table)
  /// Over the successful runs (strict: every object in the bin), as every action figure.
  std::vector<double> actions_success, actions_all, pushes, efficiency, perception, state, planning,
      reach, prediction, iterations, execution, backtracks, wall;
  /// The headline completion: strict (issue 18), objects on the floor are failures.
  double completion() const { return runs ? 100.0 * success / runs : 0.0; }
  double floorShare() const { return objects ? 100.0 * fell_off / objects : 0.0; }
};

/// A column of the tables: the runs of one object count (scenes without a group), or of one
/// group (designed scenes, by arrangement). Ordered: counts ascending, then the arrangements in
/// enum order, then any other group by name.
struct Column {
  int rank = 0;       ///< the object count; 1000 + the arrangement's place; 2000 another group
  std::string label;  ///< the count ("5") or the group ("packed-block")
  bool isCount() const { return rank < 1000; }
  bool operator<(const Column& o) const { return rank != o.rank ? rank < o.rank : label < o.label; }
};

Column columnOf(const pipeline::ExperimentRow& r) {
  if (r.group.empty()) return {r.objects, std::to_string(r.objects)};
  try {
    return {1000 + static_cast<int>(arrangementFromName(r.group)), r.group};
  } catch (const InvalidArgument&) {
    return {2000, r.group};
  }
}

using Cells = std::map<std::pair<Column, std::string>, Cell>;

Cells cellsOf(const std::vector<pipeline::ExperimentRow>& rows) {
  Cells cells;
  for (const auto& r : rows) {
    Cell& c = cells[{columnOf(r), r.strategy}];
    ++c.runs;
    c.cleared += r.cleared ? 1 : 0;
    c.grasps += r.grasps;
    c.failed_grasps += r.failed_grasps;
    c.fell_off += r.fell_off;
    c.objects += r.objects;
    c.success += r.success ? 1 : 0;
    c.actions_all.push_back(r.actions);
    if (r.success) {
      c.actions_success.push_back(r.actions);
      if (r.actions > 0) c.efficiency.push_back(static_cast<double>(r.objects) / r.actions);
    }
    c.pushes.push_back(r.pushes);
    c.perception.push_back(r.perception_s);
    c.state.push_back(r.state_s);
    c.planning.push_back(r.planning_s);
    c.reach.push_back(r.reachability_s);
    c.prediction.push_back(r.prediction_s);
    c.iterations.push_back(r.iterations);
    c.execution.push_back(r.execution_sim_s);
    c.backtracks.push_back(r.backtracks);
    c.wall.push_back(r.wall_s);
  }
  return cells;
}

std::vector<Column> columns(const std::vector<pipeline::ExperimentRow>& rows) {
  std::set<Column> s;
  for (const auto& r : rows) s.insert(columnOf(r));
  return {s.begin(), s.end()};
}

/// The object counts of the rows without a group: the x axis of the plots.
std::vector<int> counts(const std::vector<pipeline::ExperimentRow>& rows) {
  std::set<int> s;
  for (const auto& r : rows) {
    if (r.group.empty()) s.insert(r.objects);
  }
  return {s.begin(), s.end()};
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// The thesis's Table 7.1 "n° actions" (its own system on its 15 real trials), for reference.
const std::map<int, std::string> kThesisActions = {
    {3, "4.33 ± 0.58"}, {4, "7 ± 1.73"}, {5, "8 ± 1"}, {6, "9.67 ± 1.53"}, {7, "12 ± 3.46"}};

const char* colourOf(const std::string& strategy, std::size_t index) {
  if (strategy == "planner") return "#1f77b4";
  if (strategy == "grasp-only") return "#d62728";
  if (strategy == "reactive") return "#2ca02c";
  static const char* kMore[] = {"#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  return kMore[index % 4];
}

/// A line plot: x = object counts, one polyline per strategy.
std::string linePlot(const std::vector<pipeline::ExperimentRow>& rows,
                     const std::vector<std::string>& strategies, const std::string& title,
                     const std::string& y_label, bool percent,
                     double (*value)(const Cell&, bool& defined)) {
  const Cells cells = cellsOf(rows);
  const std::vector<int> xs = counts(rows);
  const double W = 640, H = 400, L = 70, R = 150, T = 40, B = 55;
  const double pw = W - L - R, ph = H - T - B;
  double y_max = percent ? 100.0 : 1.0;
  if (!percent) {
    for (const auto& [key, c] : cells) {
      bool ok = false;
      const double v = value(c, ok);
      if (ok) y_max = std::max(y_max, v);
    }
    // A round top: the next multiple of 2, 5 or 10 above the largest mean.
    const double step = y_max <= 10 ? 2 : (y_max <= 25 ? 5 : 10);
    y_max = std::ceil(y_max / step + 1e-9) * step;
  }
  const int x_lo = xs.empty() ? 0 : xs.front(), x_hi = xs.empty() ? 1 : xs.back();
  auto px = [&](double x) {
    return L + (x_hi == x_lo ? 0.5 * pw : (x - x_lo) / (x_hi - x_lo) * pw);
  };
  auto py = [&](double y) { return T + ph - y / y_max * ph; };

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{0}\" height=\"{1}\" "
      "fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{3}</text>\n",
      W, H, L + pw / 2, xmlEscape(title));
  // Grid and y ticks.
  const int y_ticks = 5;
  for (int k = 0; k <= y_ticks; ++k) {
    const double y = y_max * k / y_ticks;
    svg += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n",
                       L, py(y), L + pw, py(y));
    svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", L - 6,
                       py(y) + 4, percent ? fmt::format("{:.0f} %", y) : fmt::format("{:g}", y));
  }
  for (int x : xs) {
    svg +=
        fmt::format("<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#888\"/>\n",
                    px(x), T + ph, T + ph + 5);
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", px(x),
                       T + ph + 18, x);
  }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", L, T,
      pw, ph);
  svg += fmt::format(
      "<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">objects on the table</text>\n",
      L + pw / 2, H - 12);
  svg += fmt::format(
      "<text x=\"18\" y=\"{0:.1f}\" text-anchor=\"middle\" transform=\"rotate(-90 18 "
      "{0:.1f})\">{1}</text>\n",
      T + ph / 2, xmlEscape(y_label));
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    const char* colour = colourOf(strategies[s], s);
    std::string points;
    std::string marks;
    for (int x : xs) {
      const auto it = cells.find({Column{x, std::to_string(x)}, strategies[s]});
      if (it == cells.end()) continue;
      bool ok = false;
      const double v = value(it->second, ok);
      if (!ok) continue;
      points += fmt::format("{:.1f},{:.1f} ", px(x), py(v));
      marks += fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"><title>{} objects, {}: "
          "{:.2f}</title></circle>\n",
          px(x), py(v), colour, x, xmlEscape(strategies[s]), v);
    }
    if (!points.empty()) {
      svg +=
          fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                      points, colour);
    }
    svg += marks;
    const double ly = T + 14 + 20.0 * static_cast<double>(s);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"{3}\" "
        "stroke-width=\"2\"/>\n",
        L + pw + 15, ly, L + pw + 40, colour);
    svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\">{}</text>\n", L + pw + 46, ly + 4,
                       xmlEscape(strategies[s]));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace

std::string resultsCsv(const std::vector<pipeline::ExperimentRow>& rows) {
  std::string out =
      "scene,strategy,objects,cleared,success,actions,pushes,grasps,failed_grasps,backtracks,"
      "iterations,"
      "fell_off,"
      "perception_s,state_s,planning_s,reachability_s,execution_sim_s,wall_s,removed,stop,group,"
      "prediction_s,pushes_predicted,first_actions_changed,faults,faults_fired\n";
  for (const auto& r : rows) {
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{},{},{},"
        "{:.4f},{},{},{},{}\n",
        csvField(r.scene), csvField(r.strategy), r.objects, r.cleared ? 1 : 0, r.success ? 1 : 0,
        r.actions, r.pushes, r.grasps, r.failed_grasps, r.backtracks, r.iterations, r.fell_off,
        r.perception_s, r.state_s, r.planning_s, r.reachability_s, r.execution_sim_s, r.wall_s,
        r.removed, csvField(r.stop), csvField(r.group), r.prediction_s, r.pushes_predicted,
        r.first_actions_changed, csvField(r.faults), csvField(r.faults_fired));
  }
  return out;
}

namespace {

/// Table 7.1 layout: metrics down, object counts across, one line per strategy.
std::string table71Section(const std::vector<pipeline::ExperimentRow>& rows,
                           const std::vector<std::string>& strategies) {
  std::string md;
  const Cells cells = cellsOf(rows);
  const std::vector<Column> xs = columns(rows);
  // --- Table 7.1 layout: metrics down, object counts (then arrangements) across, one line per
  // strategy.
  md += "## Table 7.1, with the baselines beside the planner\n\n";
  md +=
      "Completion is strict: every object in the bin (an object on the floor is a failure); "
      "'no object on the table' counts the floor as gone. Actions and efficiency: mean ± std over "
      "the successful runs (as the thesis's Table 7.1, which had no floor); "
      "times: mean ± std "
      "per run over all runs, summed over its iterations (perception = rendering + segmentation; "
      "planning = "
      "state generation + planner + IK, the thesis's planning subsystem; execution = simulated "
      "time).\n\n";
  md += "| | strategy |";
  for (const Column& x : xs) md += " " + x.label + (x.isCount() ? " objects |" : " |");
  md += "\n|---|---|";
  for (std::size_t i = 0; i < xs.size(); ++i) md += "---|";
  md += "\n";
  auto line = [&](const std::string& metric, const std::string& strategy, auto text) {
    md += "| " + metric + " | " + strategy + " |";
    for (const Column& x : xs) {
      const auto it = cells.find({x, strategy});
      md += " " + (it == cells.end() ? std::string("–") : text(it->second)) + " |";
    }
    md += "\n";
  };
  auto planning_total = [](const Cell& c) {
    std::vector<double> v;
    for (std::size_t i = 0; i < c.state.size(); ++i)
      v.push_back(c.state[i] + c.planning[i] + c.reach[i]);
    return v;
  };
  for (const auto& s : strategies) {
    line("completion (every object in the bin)", s, [](const Cell& c) {
      return fmt::format("{:.0f} % ({}/{})", c.completion(), c.success, c.runs);
    });
  }
  for (const auto& s : strategies) {
    line("no object on the table (floor counted)", s, [](const Cell& c) {
      return fmt::format("{:.0f} % ({}/{})", c.runs ? 100.0 * c.cleared / c.runs : 0.0, c.cleared,
                         c.runs);
    });
  }
  for (const auto& s : strategies) {
    line("objects on the floor", s, [](const Cell& c) {
      return fmt::format("{:.1f} % ({}/{})", c.floorShare(), c.fell_off, c.objects);
    });
  }
  for (const auto& s : strategies)
    line("n° actions", s, [](const Cell& c) { return pm(stat(c.actions_success)); });
  md += "| n° actions | thesis (Table 7.1) |";
  for (const Column& x : xs) {
    const auto it = x.isCount() ? kThesisActions.find(x.rank) : kThesisActions.end();
    md += " " + (it == kThesisActions.end() ? std::string("–") : it->second) + " |";
  }
  md += "\n";
  for (const auto& s : strategies) {
    line("grasp success", s, [](const Cell& c) {
      return c.grasps
                 ? fmt::format("{:.0f} % ({}/{})", 100.0 * (c.grasps - c.failed_grasps) / c.grasps,
                               c.grasps - c.failed_grasps, c.grasps)
                 : std::string("–");
    });
  }
  for (const auto& s : strategies) {
    line("efficiency (objects/actions)", s,
         [](const Cell& c) { return pm(stat(c.efficiency), 2); });
  }
  for (const auto& s : strategies)
    line("perception [s]", s, [](const Cell& c) { return pm(stat(c.perception), 2); });
  for (const auto& s : strategies) {
    line("planning [s]", s, [&](const Cell& c) { return pm(stat(planning_total(c)), 3); });
  }
  for (const auto& s : strategies) {
    line("push prediction [s]", s, [](const Cell& c) { return pm(stat(c.prediction), 2); });
  }
  for (const auto& s : strategies)
    line("execution [s, sim]", s, [](const Cell& c) { return pm(stat(c.execution)); });
  for (const auto& s : strategies)
    line("n° backtracks", s,
         [](const Cell& c) { return fmt::format("{:.2f}", stat(c.backtracks).mean); });
  md += "\n";

  return md;
}

/// One line per (object count, strategy), every column.
std::string perCountSection(const std::vector<pipeline::ExperimentRow>& rows,
                            const std::vector<std::string>& strategies) {
  std::string md;
  const Cells cells = cellsOf(rows);
  const std::vector<Column> xs = columns(rows);
  // --- One line per (count or arrangement, strategy), every column.
  md += "## Per object count and strategy\n\n";
  if (std::any_of(xs.begin(), xs.end(), [](const Column& x) { return !x.isCount(); })) {
    md += "Designed scenes on lines of their own, by arrangement (objects: its name).\n\n";
  }
  md +=
      "| objects | strategy | runs | completion | actions (successful) | actions (all) | pushes | "
      "grasp success | "
      "objects/actions | perception s | state s | planning s | reachability s | execution s (sim) "
      "| backtracks | "
      "fell off | wall s |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Column& x : xs) {
    for (const auto& s : strategies) {
      const auto it = cells.find({x, s});
      if (it == cells.end()) continue;
      const Cell& c = it->second;
      md += fmt::format(
          "| {} | {} | {} | {:.0f} % | {} | {} | {:.2f} | {} | {} | {:.2f} | {:.3f} | {:.4f} | "
          "{:.3f} | {:.1f} | {:.2f} | "
          "{} | {:.1f} |\n",
          x.label, s, c.runs, c.completion(), pm(stat(c.actions_success)), pm(stat(c.actions_all)),
          stat(c.pushes).mean,
          c.grasps ? fmt::format("{:.0f} %", 100.0 * (c.grasps - c.failed_grasps) / c.grasps)
                   : std::string("–"),
          pm(stat(c.efficiency), 2), stat(c.perception).mean, stat(c.state).mean,
          stat(c.planning).mean, stat(c.reach).mean, stat(c.execution).mean,
          stat(c.backtracks).mean, c.fell_off, stat(c.wall).mean);
    }
  }
  md += "\n";

  return md;
}

using RowsBy = std::map<std::pair<std::string, std::string>, const pipeline::ExperimentRow*>;

/// One line of the paired table: strategy `s` against the planner on the planner's rows that
/// `keep` accepts.
template <class Keep>
std::string pairedLine(const std::vector<pipeline::ExperimentRow>& rows, const RowsBy& by,
                       const std::string& s, const std::string& label, Keep keep) {
  std::vector<double> pa, sa;
  int fewer = 0, equal = 0, more = 0, only_p = 0, only_s = 0;
  for (const auto& r : rows) {
    if (r.strategy != "planner" || !keep(r)) continue;
    const auto it = by.find({r.scene, s});
    if (it == by.end()) continue;
    const pipeline::ExperimentRow& o = *it->second;
    if (r.success && o.success) {
      pa.push_back(r.actions);
      sa.push_back(o.actions);
      (r.actions < o.actions ? fewer : r.actions == o.actions ? equal : more) += 1;
    } else if (r.success) {
      ++only_p;
    } else if (o.success) {
      ++only_s;
    }
  }
  return fmt::format("| {} | {} | {} | {} | {} / {} / {} | {} | {} |\n", label, pa.size(),
                     pm(stat(pa), 2), pm(stat(sa), 2), fewer, equal, more, only_p, only_s);
}

/// Each other strategy against the planner, scene by scene (empty without the planner); with
/// designed scenes, a line per arrangement after each strategy's line over all scenes.
std::string pairedSection(const std::vector<pipeline::ExperimentRow>& rows,
                          const std::vector<std::string>& strategies) {
  std::string md;
  const bool has_planner =
      std::find(strategies.begin(), strategies.end(), "planner") != strategies.end();
  if (!has_planner || strategies.size() < 2) return md;
  md += "## Against the planner, scene by scene\n\n";
  md +=
      "On the scenes both cleared with every object in the bin: mean actions of each. Then the "
      "scenes only one of the two cleared so.\n\n";
  md +=
      "| strategy | scenes both cleared | planner actions | its actions | planner fewer / equal "
      "/ more | "
      "only planner cleared | only it cleared |\n|---|---|---|---|---|---|---|\n";
  RowsBy by;
  for (const auto& r : rows) by[{r.scene, r.strategy}] = &r;
  std::vector<Column> groups = columns(rows);
  groups.erase(
      std::remove_if(groups.begin(), groups.end(), [](const Column& c) { return c.isCount(); }),
      groups.end());
  for (const auto& s : strategies) {
    if (s == "planner") continue;
    md += pairedLine(rows, by, s, s, [](const pipeline::ExperimentRow&) { return true; });
    for (const Column& g : groups) {
      md += pairedLine(rows, by, s, s + ", " + g.label,
                       [&](const pipeline::ExperimentRow& r) { return r.group == g.label; });
    }
  }
  md += "\n";
  return md;
}

/// Actions of one strategy against grasp-only's on the tables both cleared strictly: the sums
/// over those tables and how many there were.
struct AgainstGraspOnly {
  double actions = 0.0;
  double grasp_only_actions = 0.0;
  int tables = 0;
};

/// The headline of issue 32: action efficiency as Σ objects / Σ actions over the strict
/// successes, pushes per table over all runs, and the actions against grasp-only's where
/// grasp-only cleared the table (what a push that a direct grasp made unnecessary costs).
std::string efficiencySection(const std::vector<pipeline::ExperimentRow>& rows,
                              const std::vector<std::string>& strategies) {
  const std::vector<Column> cols = columns(rows);
  struct Sums {
    double objects = 0.0, actions = 0.0, pushes = 0.0;
    int runs = 0, success = 0;
  };
  std::map<std::pair<Column, std::string>, Sums> sums;
  std::map<std::pair<Column, std::string>, AgainstGraspOnly> against;
  RowsBy by;
  for (const auto& r : rows) by[{r.scene, r.strategy}] = &r;
  for (const auto& r : rows) {
    Sums& x = sums[{columnOf(r), r.strategy}];
    ++x.runs;
    x.pushes += r.pushes;
    if (r.success) {
      ++x.success;
      x.objects += r.objects;
      x.actions += r.actions;
    }
    const auto g = by.find({r.scene, "grasp-only"});
    if (r.strategy == "grasp-only" || g == by.end() || !g->second->success || !r.success) continue;
    AgainstGraspOnly& a = against[{columnOf(r), r.strategy}];
    a.actions += r.actions;
    a.grasp_only_actions += g->second->actions;
    ++a.tables;
  }
  std::string md = "## Action efficiency\n\n";
  md +=
      "Objects per action: Σ objects / Σ actions over the runs that put every object in the bin. "
      "Pushes per table: mean over all runs. Against grasp-only: on the tables grasp-only cleared "
      "(and the strategy too), Σ the strategy's actions against Σ grasp-only's — the actions a "
      "direct grasp made unnecessary.\n\n| | strategy |";
  for (const Column& c : cols) md += " " + c.label + (c.isCount() ? " objects |" : " |");
  md += "\n|---|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) md += "---|";
  md += "\n";
  const auto line = [&](const std::string& what, const std::string& st, const auto& cell) {
    md += "| " + what + " | " + st + " |";
    for (const Column& c : cols) md += " " + cell(c) + " |";
    md += "\n";
  };
  for (const std::string& st : strategies) {
    line("objects per action", st, [&](const Column& c) {
      const auto it = sums.find({c, st});
      if (it == sums.end() || it->second.actions <= 0) return std::string("–");
      return fmt::format("{:.2f} ({}/{})", it->second.objects / it->second.actions,
                         static_cast<int>(it->second.objects),
                         static_cast<int>(it->second.actions));
    });
  }
  for (const std::string& st : strategies) {
    line("pushes per table", st, [&](const Column& c) {
      const auto it = sums.find({c, st});
      return it == sums.end() ? std::string("–")
                              : fmt::format("{:.2f}", it->second.pushes / it->second.runs);
    });
  }
  for (const std::string& st : strategies) {
    if (st == "grasp-only") continue;
    line("actions against grasp-only", st, [&](const Column& c) {
      const auto it = against.find({c, st});
      if (it == against.end() || it->second.grasp_only_actions <= 0) return std::string("–");
      const AgainstGraspOnly& a = it->second;
      return fmt::format("{:+.0f} % ({:.0f} vs {:.0f}, {} tables)",
                         100.0 * (a.actions / a.grasp_only_actions - 1.0), a.actions,
                         a.grasp_only_actions, a.tables);
    });
  }
  md += "\n";
  return md;
}

/// The runs that did not clear the table.
std::string failedSection(const std::vector<pipeline::ExperimentRow>& rows) {
  std::string md;
  // --- What did not clear.
  std::vector<const pipeline::ExperimentRow*> failed;
  for (const auto& r : rows) {
    if (!r.success) failed.push_back(&r);
  }
  md += fmt::format("## Runs that failed: an object left on the table or on the floor ({})\n\n",
                    failed.size());
  if (!failed.empty()) {
    md +=
        "Traces: `runs/<scene>__<strategy>/trace.jsonl`.\n\n| scene | strategy | objects | removed "
        "| fell off | stop |\n"
        "|---|---|---|---|---|---|\n";
    for (const pipeline::ExperimentRow* r : failed) {
      const std::string objects = r->group.empty() ? std::to_string(r->objects)
                                                   : fmt::format("{} ({})", r->objects, r->group);
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", r->scene, r->strategy, objects,
                        r->removed, r->fell_off, r->stop);
    }
  }
  return md;
}

}  // namespace

std::string resultsMarkdown(const std::vector<pipeline::ExperimentRow>& rows,
                            const std::vector<std::string>& strategies,
                            const ExperimentInfo& info) {
  std::string md = "# tableclear bench\n\n";
  if (info.interrupted) {
    md += fmt::format(
        "**Interrupted**: {} runs did not run (rows `not_run`); the runs in progress then stopped "
        "as `cancelled`. These tables are not a result.\n\n",
        info.not_run);
  }
  md += fmt::format("- command: `{}`\n- physics: {}; perception: {}; scenes: {}\n", info.command,
                    info.physics, info.perception, info.scenes);
  if (info.shards > 1) {
    md += fmt::format(
        "- {} runs in {} shards, on up to {} worker threads each, {:.1f} s wall summed over the "
        "shards\n\n",
        rows.size(), info.shards, info.jobs, info.wall_s);
  } else {
    md += fmt::format("- {} runs on {} worker threads, {:.1f} s wall in all\n\n", rows.size(),
                      info.jobs, info.wall_s);
  }
  md += efficiencySection(rows, strategies);
  md += table71Section(rows, strategies);
  md += perCountSection(rows, strategies);
  md += pairedSection(rows, strategies);
  md += failedSection(rows);
  return md;
}

std::string completionSvg(const std::vector<pipeline::ExperimentRow>& rows,
                          const std::vector<std::string>& strategies) {
  return linePlot(rows, strategies, "Every object in the bin", "completion rate (strict)", true,
                  [](const Cell& c, bool& ok) {
                    ok = c.runs > 0;
                    return c.completion();
                  });
}

std::string actionsSvg(const std::vector<pipeline::ExperimentRow>& rows,
                       const std::vector<std::string>& strategies) {
  return linePlot(rows, strategies, "Actions to clear the table", "mean actions (successful runs)",
                  false, [](const Cell& c, bool& ok) {
                    ok = !c.actions_success.empty();
                    return stat(c.actions_success).mean;
                  });
}

}  // namespace tableclear::report

namespace tableclear::report {
namespace {

constexpr const char* kShardFormat = "tableclear-bench-shard/1";

/// A row under the names of results.csv's columns.
nlohmann::json rowJson(const pipeline::ExperimentRow& r) {
  return {{"scene", r.scene},
          {"strategy", r.strategy},
          {"objects", r.objects},
          {"cleared", r.cleared},
          {"success", r.success},
          {"actions", r.actions},
          {"pushes", r.pushes},
          {"grasps", r.grasps},
          {"failed_grasps", r.failed_grasps},
          {"backtracks", r.backtracks},
          {"iterations", r.iterations},
          {"fell_off", r.fell_off},
          {"perception_s", r.perception_s},
          {"state_s", r.state_s},
          {"planning_s", r.planning_s},
          {"reachability_s", r.reachability_s},
          {"execution_sim_s", r.execution_sim_s},
          {"wall_s", r.wall_s},
          {"removed", r.removed},
          {"stop", r.stop},
          {"group", r.group},
          {"prediction_s", r.prediction_s},
          {"pushes_predicted", r.pushes_predicted},
          {"first_actions_changed", r.first_actions_changed},
          {"faults", r.faults},
          {"faults_fired", r.faults_fired}};
}

pipeline::ExperimentRow rowFromJson(const nlohmann::json& j) {
  pipeline::ExperimentRow r;
  j.at("scene").get_to(r.scene);
  j.at("strategy").get_to(r.strategy);
  j.at("objects").get_to(r.objects);
  j.at("cleared").get_to(r.cleared);
  j.at("success").get_to(r.success);
  j.at("actions").get_to(r.actions);
  j.at("pushes").get_to(r.pushes);
  j.at("grasps").get_to(r.grasps);
  j.at("failed_grasps").get_to(r.failed_grasps);
  j.at("backtracks").get_to(r.backtracks);
  j.at("iterations").get_to(r.iterations);
  j.at("fell_off").get_to(r.fell_off);
  j.at("perception_s").get_to(r.perception_s);
  j.at("state_s").get_to(r.state_s);
  j.at("planning_s").get_to(r.planning_s);
  j.at("reachability_s").get_to(r.reachability_s);
  j.at("execution_sim_s").get_to(r.execution_sim_s);
  j.at("wall_s").get_to(r.wall_s);
  j.at("removed").get_to(r.removed);
  j.at("stop").get_to(r.stop);
  j.at("group").get_to(r.group);
  j.at("prediction_s").get_to(r.prediction_s);
  j.at("pushes_predicted").get_to(r.pushes_predicted);
  j.at("first_actions_changed").get_to(r.first_actions_changed);
  // Shards written before issue 20 have no fault columns: no faults were injected.
  r.faults = j.value("faults", std::string("none"));
  r.faults_fired = j.value("faults_fired", std::string());
  return r;
}

}  // namespace

std::string shardJson(const ShardManifest& shard) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < shard.rows.size(); ++i) {
    nlohmann::json row = rowJson(shard.rows[i]);
    row["cell"] = shard.row_cells.at(i);
    rows.push_back(std::move(row));
  }
  const nlohmann::json j = {{"format", kShardFormat},
                            {"shard", shard.index},
                            {"shards", shard.count},
                            {"bench", shard.bench},
                            {"cells", shard.cells},
                            {"strategies", shard.strategies},
                            {"info",
                             {{"command", shard.info.command},
                              {"physics", shard.info.physics},
                              {"perception", shard.info.perception},
                              {"scenes", shard.info.scenes},
                              {"jobs", shard.info.jobs},
                              {"wall_s", shard.info.wall_s}}},
                            {"errors", shard.errors},
                            {"rows", rows}};
  return j.dump(1) + "\n";
}

ShardManifest shardFromJson(const std::string& text, const std::string& path) {
  nlohmann::json j = parseJson(text, path);
  ShardManifest s;
  try {
    if (!j.is_object() || j.value("format", std::string()) != kShardFormat) {
      throw InputError(ExitCode::kInvalidContent,
                       path + ": not a bench shard manifest (format is not \"" +
                           std::string(kShardFormat) + "\")");
    }
    j.at("shard").get_to(s.index);
    j.at("shards").get_to(s.count);
    j.at("bench").get_to(s.bench);
    j.at("cells").get_to(s.cells);
    j.at("strategies").get_to(s.strategies);
    const nlohmann::json& info = j.at("info");
    info.at("command").get_to(s.info.command);
    info.at("physics").get_to(s.info.physics);
    info.at("perception").get_to(s.info.perception);
    info.at("scenes").get_to(s.info.scenes);
    info.at("jobs").get_to(s.info.jobs);
    info.at("wall_s").get_to(s.info.wall_s);
    j.at("errors").get_to(s.errors);
    for (const nlohmann::json& row : j.at("rows")) {
      s.rows.push_back(rowFromJson(row));
      s.row_cells.push_back(row.at("cell").get<std::size_t>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(ExitCode::kInvalidContent, path + ": " + e.what());
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw InputError(ExitCode::kInvalidContent,
                     fmt::format("{}: shard {}/{} is not 1 <= K <= N", path, s.index, s.count));
  }
  for (std::size_t cell : s.row_cells) {
    if (cell >= s.cells || !pipeline::inShard(cell, s.index, s.count)) {
      throw InputError(ExitCode::kInvalidContent,
                       fmt::format("{}: row of cell {} does not belong to shard {}/{} of {} cells",
                                   path, cell, s.index, s.count, s.cells));
    }
  }
  return s;
}

}  // namespace tableclear::report
