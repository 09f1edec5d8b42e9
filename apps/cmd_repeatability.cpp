// SPDX-License-Identifier: BSD-3-Clause
// scanfeat repeatability: how often landmarks are found again in the next scan of a log with
// corrected poses.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "common.h"
#include "output.h"
#include <nlohmann/json.hpp>
#include "scanfeat/evaluation/repeatability.h"
#include "scanfeat/landmarks/line_quality.h"
#include "scanfeat/visualization/landmark_renderer.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {

struct RepeatOptions {
  std::vector<std::string> inputs;
  std::string failures_dir;
  int max_failures = 4;
  std::optional<double> tol_line_distance, tol_point;
  std::string rule = "sampled";
  std::string per_line;        // JSON Lines: every line's quality figure and whether it was found
  double min_stability = 0.0;  // --rule all: count only the lines that score at least this
  ParamOptions params;
  InputOptions input;
};

struct Failure {
  double misses = 0;  // missed lines and real corners: the types with a target
  ScanView view;
};

// The table of the rule that counts every line (--rule all): per source and over all of them.
void printLineRule(const std::vector<std::string>& order,
                   std::map<std::string, eval::LineRuleStats>& per_source,
                   std::map<std::string, long>& without_pose, double min_stability) {
  const eval::LineRule rule;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "Lines found again in the next scan, counting every line: a line of scan k+1 "
                "within %.0f deg of it passes within %.0f cm of its segment's midpoint.",
                rad2deg(rule.angle), 100 * rule.distance);
  std::cout << buf;
  if (min_stability > 0) {
    std::snprintf(buf, sizeof buf,
                  " Only the lines of both scans with a stability score of at least %.2f.",
                  min_stability);
    std::cout << buf;
  }
  std::cout << "\n\n"
            << "| source | scan pairs | share found again | found again per scan | not "
               "found again per scan |\n|---|---:|---:|---:|---:|\n";
  eval::LineRuleStats all;
  auto row = [&buf](const std::string& name, const eval::LineRuleStats& st) {
    std::snprintf(buf, sizeof buf, " | %ld | %.3f | %.2f | %.2f |\n", st.pairs, st.share(),
                  st.foundPerScan(), st.notFoundPerScan());
    std::cout << "| " << name << buf;
  };
  for (const auto& src : order) {
    if (without_pose.count(src)) continue;
    const auto& st = per_source[src];
    row(src, st);
    all.pairs += st.pairs, all.found += st.found, all.not_found += st.not_found;
  }
  if (order.size() > 1) row("all", all);
  std::cout << "\nLines not found again, by reason, per scan pair (lineLoss in repeatability.h: at "
               "the moved midpoint and the next scan's beam nearest to it):\n\n"
               "| source | out of view | no return | occluded | gone | a line at another angle "
               "| no line |\n|---|---:|---:|---:|---:|---:|---:|\n";
  auto reasons = [&buf](const std::string& name, const eval::LineRuleStats& st) {
    std::cout << "| " << name;
    for (int k = 1; k < eval::kLineLosses; ++k) {
      std::snprintf(buf, sizeof buf, " | %.2f",
                    st.pairs ? static_cast<double>(st.by_loss[k]) / st.pairs : 0.0);
      std::cout << buf;
    }
    std::cout << " |\n";
  };
  for (const auto& src : order)
    if (!without_pose.count(src)) {
      const auto& st = per_source[src];
      reasons(src, st);
      for (int k = 0; k < eval::kLineLosses; ++k) all.by_loss[k] += st.by_loss[k];
    }
  if (order.size() > 1) reasons("all", all);
  std::cout << "\n";
}

// How well the lines' stability score predicts the rule's outcome (--rule all).
void printStability(const eval::StabilityStats& st) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "Lines by stability score (line_quality.h), counting every line as above: "
                "area under the ROC curve %.3f over %ld lines; the top half found again %.3f, "
                "the top quarter %.3f.\n\n",
                st.auc(), st.lines(), st.topShare(0.5), st.topShare(0.25));
  std::cout << buf
            << "| stability | lines | mean score | share found again |\n"
               "|---|---:|---:|---:|\n";
  for (int b = 0; b < eval::StabilityStats::kBands; ++b) {
    const double lo = static_cast<double>(b) / eval::StabilityStats::kBands;
    const double hi = static_cast<double>(b + 1) / eval::StabilityStats::kBands;
    if (st.bandLines(b))
      std::snprintf(buf, sizeof buf, "| %.1f-%.1f | %ld | %.3f | %.3f |\n", lo, hi, st.bandLines(b),
                    st.bandMeanScore(b), st.bandShare(b));
    else
      std::snprintf(buf, sizeof buf, "| %.1f-%.1f | 0 | - | - |\n", lo, hi);
    std::cout << buf;
  }
  std::cout << "\n";
}

// Only the lines of a pair of scans that score at least min_stability (line_quality.h), as a
// front end that keeps the stable ones would see them: scan k's as found (prev) and moved into
// scan k+1's frame (moved, filtered by the same lines' scores), and scan k+1's.
struct StableLines {
  Landmarks prev, moved, next;
  StableLines(const Landmarks& p, const Landmarks& m, const Landmarks& n, double min_stability) {
    for (std::size_t i = 0; i < p.lines.size(); ++i)
      if (lineStability(p.lines[i]) >= min_stability) {
        prev.lines.push_back(p.lines[i]);
        moved.lines.push_back(m.lines[i]);
      }
    for (const LineSegment& l : n.lines)
      if (lineStability(l) >= min_stability) next.lines.push_back(l);
  }
};

// One JSON object per line of scan k: its quality figure and the rule's outcome (`losses`, one
// per line, from countLinesByRule).
void appendLineRecords(const std::string& source, int scan, const Landmarks& prev,
                       const std::vector<eval::LineLoss>& losses, std::string* out,
                       eval::StabilityStats& stats) {
  char buf[440];
  for (std::size_t i = 0; i < prev.lines.size(); ++i) {
    const LineQuality q = lineQuality(prev.lines[i]);
    const eval::LineLoss loss = losses[i];
    const bool found = loss == eval::LineLoss::found;
    stats.add(q.stability, found);
    if (out) {
      std::snprintf(buf, sizeof buf,
                    ",\"scan\":%d,\"line\":%zu,\"readings\":%d,\"extent\":%.6g,"
                    "\"residual\":%.6g,\"sigma_theta\":%.6g,\"sigma_offset\":%.6g,"
                    "\"range\":%.6g,\"incidence\":%.6g,\"stability\":%.6g,\"found\":%s,"
                    "\"loss\":\"%s\"}\n",
                    scan, i, q.readings, q.extent, q.residual, q.sigma_theta, q.sigma_offset,
                    q.range, q.incidence, q.stability, found ? "true" : "false",
                    eval::toString(loss));
      *out += "{\"source\":" + nlohmann::json(source).dump() + buf;
    }
  }
}

// The tables: per source (and all), the share found again; the real corners not found again.
void printTables(const std::vector<std::string>& order,
                 std::map<std::string, eval::RepeatabilityStats>& per_source,
                 std::map<std::string, long>& without_pose) {
  const char* names[eval::kTypes] = {"lines", "circles", "real corners", "virtual corners",
                                     "edges"};
  std::cout << "Found again in the next scan: among the landmarks the next scan samples (and among "
               "all).\n\n";
  std::cout << "| source | scan pairs | ";
  for (const char* n : names) std::cout << n << " | ";
  std::cout << "\n|---|---:|";
  for (int t = 0; t < eval::kTypes; ++t) std::cout << "---:|";
  std::cout << "\n";
  char buf[160];
  eval::RepeatabilityStats all;
  auto row = [&](const std::string& name, const eval::RepeatabilityStats& st) {
    std::cout << "| " << name << " | " << st.pairs << " | ";
    for (int t = 0; t < eval::kTypes; ++t) {
      if (st.seen[t])
        std::snprintf(buf, sizeof buf, "%.3f of %ld (all: %.3f of %ld) | ", st.sampledShare(t),
                      st.sampled[t], st.share(t), st.seen[t]);
      else
        std::snprintf(buf, sizeof buf, "- | ");
      std::cout << buf;
    }
    std::cout << "\n";
  };
  for (const auto& src : order) {
    const auto& st = per_source[src];
    if (without_pose.count(src)) {
      std::cout << "| " << src << " | - | (no poses in the input: " << without_pose[src]
                << " scans) |\n";
      continue;
    }
    row(src, st);
    all.pairs += st.pairs;
    for (int t = 0; t < eval::kTypes; ++t) {
      all.seen[t] += st.seen[t], all.again[t] += st.again[t];
      all.sampled[t] += st.sampled[t], all.sampled_again[t] += st.sampled_again[t];
    }
    all.corner_walls_missed += st.corner_walls_missed;
    all.corner_called_virtual += st.corner_called_virtual;
    all.corner_other += st.corner_other;
  }
  if (order.size() > 1) row("all", all);
  std::cout << "\nSampled real corners not found again, by reason:\n\n"
               "| source | a wall not found again | both walls found, corner called virtual | "
               "other |\n|---|---:|---:|---:|\n";
  for (const auto& src : order) {
    const auto& st = per_source[src];
    if (!without_pose.count(src))
      std::cout << "| " << src << " | " << st.corner_walls_missed << " | "
                << st.corner_called_virtual << " | " << st.corner_other << " |\n";
  }
}

int runRepeat(const RepeatOptions& o) {
  const bool every_line = o.rule == "all";
  LandmarkParams params;
  io::ReadOptions read;
  Status s = buildSettings(o.params, o.input, params, read);
  if (s.ok() && o.max_failures < 0)
    s = Status::error(StatusCode::invalid_parameter, "--max-failures must be >= 0");
  for (const auto& [name, v] : {std::pair{"--line-distance", o.tol_line_distance},
                                std::pair{"--point-distance", o.tol_point}})
    if (s.ok() && v && !(*v > 0 && *v < 1e3))
      s = Status::error(StatusCode::invalid_parameter,
                        std::string(name) + " must be a distance in (0, 1000) m");
  if (s.ok() && !o.per_line.empty() && !every_line)
    s = Status::error(StatusCode::invalid_parameter, "--per-line needs --rule all");
  if (s.ok() && !o.per_line.empty()) s = refuseInput(o.per_line);
  if (s.ok() && !(o.min_stability >= 0 && o.min_stability < 1))
    s = Status::error(StatusCode::invalid_parameter, "--min-stability must lie in [0, 1)");
  if (s.ok() && o.min_stability > 0 && !every_line)
    s = Status::error(StatusCode::invalid_parameter, "--min-stability needs --rule all");
  if (!s.ok()) return usageError(s);
  eval::Tolerances tol = eval::repeatabilityTolerances();
  if (o.tol_line_distance) tol.line_distance = *o.tol_line_distance;
  if (o.tol_point) tol.real_corner = tol.edge = *o.tol_point;
  std::vector<std::string> files;
  const int empty_dirs = expandInputs(o.inputs, files);
  ScanExtractor ex;
  ex.setParams(params);
  MotionTracker motion;
  std::vector<std::string> order;
  std::map<std::string, eval::RepeatabilityStats> per_source;
  std::map<std::string, eval::LineRuleStats> by_rule;
  eval::StabilityStats stability;
  std::vector<eval::LineLoss> losses;  // per line of the last scan pair
  std::string per_line;
  std::map<std::string, long> without_pose;
  std::string prev_source;
  Landmarks prev;
  eval::Pose prev_pose{};
  int prev_index = 0;
  bool have_prev = false;
  std::vector<Failure> worst;
  int failures = empty_dirs;
  failures += forEachScan(files, read, o.input.keep_going, [&](io::ScanInput& in) {
    const auto twist = inputTwist(motion, in, params.preprocess);
    if (!per_source.count(in.source)) {
      order.push_back(in.source);
      per_source[in.source];
    }
    if (in.source != prev_source) have_prev = false;
    prev_source = in.source;
    Landmarks lm;
    double t_us;
    Status st = extractInput(ex, in, twist, lm, t_us);
    if (!st.ok()) {
      reportError(in.position(), st.message);
      ++failures;
      have_prev = false;
      return;
    }
    if (!in.record.pose) {
      ++without_pose[in.source];
      have_prev = false;
      return;
    }
    const eval::Pose pose = *in.record.pose;
    if (have_prev) {
      const Landmarks moved = eval::transformLandmarks(prev, prev_pose, pose);
      Landmarks missed;
      const Scan& sc = ex.scan();
      std::vector<Eigen::Vector2d> pts(sc.readings());
      for (std::size_t k = 0; k < pts.size(); ++k) pts[k] = Eigen::Vector2d(sc.x[k], sc.y[k]);
      eval::countRepeated(moved, lm, pts, tol, per_source[in.source], &missed);
      if (every_line) {
        const StableLines kept(prev, moved, lm, o.min_stability);
        eval::countLinesByRule(kept.moved, kept.next, sc, eval::LineRule(), by_rule[in.source],
                               &losses);
        appendLineRecords(in.source, prev_index, kept.prev, losses,
                          o.per_line.empty() ? nullptr : &per_line, stability);
      }
      std::size_t missed_real = 0;
      for (const auto& c : missed.corners) missed_real += c.type == CornerType::real;
      const double score = static_cast<double>(missed.lines.size() + missed_real);
      if (!o.failures_dir.empty() && o.max_failures > 0 && score > 0 &&
          (worst.size() < static_cast<std::size_t>(o.max_failures) ||
           score > worst.back().misses)) {
        Failure f;
        f.misses = score;
        makeScanView(ex.scan(), ex.pipeline().segmentation(), lm, f.view);
        f.view.ghosts = missed;
        f.view.ghost_label = "previous scan: sampled, not found";
        f.view.title = in.source + "  scan " + std::to_string(in.index) +
                       " (black: landmarks of scan " + std::to_string(in.index - 1) +
                       " that this scan samples but did not find)";
        worst.push_back(std::move(f));
        std::sort(worst.begin(), worst.end(),
                  [](const Failure& a, const Failure& b) { return a.misses > b.misses; });
        if (worst.size() > static_cast<std::size_t>(o.max_failures)) worst.pop_back();
      }
    }
    prev = lm;
    prev_pose = pose;
    prev_index = in.index;
    have_prev = true;
  });
  if (every_line) {
    printLineRule(order, by_rule, without_pose, o.min_stability);
    printStability(stability);
  }
  if (!o.per_line.empty()) {
    const Status w = replaceFileWith(o.per_line, per_line);
    if (!w.ok()) {
      reportError(o.per_line, w.message);
      ++failures;
    }
  }
  printTables(order, per_source, without_pose);
  if (!o.failures_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.failures_dir, ec);
    LandmarkRenderer renderer;
    int k = 0;
    for (const auto& f : worst) {
      const std::string png =
          (fs::path(o.failures_dir) / ("failure-" + std::to_string(++k) + ".png")).string();
      Status r = writeReplacing(
          png, [&](const std::string& where) { return renderer.render(f.view, where); });
      if (!r.ok()) {
        reportError(png, r.message);
        ++failures;
        break;
      }
      std::cerr << "scanfeat: " << png << ": " << f.view.title << "\n";
    }
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupRepeatability(CLI::App& app) {
  auto o = std::make_shared<RepeatOptions>();
  CLI::App* cmd = app.add_subcommand(
      "repeatability",
      "share of landmarks found again in the next scan (logs with corrected poses), as a table");
  cmd->add_option("inputs", o->inputs, "CARMEN logs (or other inputs with poses), or directories")
      ->required();
  cmd->add_option("--failures", o->failures_dir,
                  "write pictures of the scans with the most landmarks not found again");
  cmd->add_option("--max-failures", o->max_failures, "how many such pictures")
      ->capture_default_str();
  cmd->add_option("--line-distance", o->tol_line_distance,
                  "line tolerance on d [m] (default 0.10)");
  cmd->add_option("--point-distance", o->tol_point,
                  "real corner and edge tolerance [m] (default 0.15)");
  cmd->add_option("--rule", o->rule,
                  "sampled: among the landmarks the next scan samples (and all); all: also every "
                  "line, found again within 3 deg and 10 cm of its segment's midpoint")
      ->check(CLI::IsMember({"sampled", "all"}))
      ->capture_default_str();
  cmd->add_option("--per-line", o->per_line,
                  "with --rule all: write every line's quality figure (line_quality.h) and "
                  "whether it was found again, as JSON Lines");
  cmd->add_option("--min-stability", o->min_stability,
                  "with --rule all: count only the lines (of both scans) whose stability score "
                  "is at least this, as a front end that keeps the stable ones sees them")
      ->capture_default_str();
  o->params.add(*cmd);
  o->input.add(*cmd);
  cmd->callback([o]() {
    const int rc = runRepeat(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
