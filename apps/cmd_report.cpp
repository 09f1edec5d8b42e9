// SPDX-License-Identifier: BSD-3-Clause
// scanfeat report: a static HTML report (parameters, counts, timing, charts, pictures).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "batch.h"
#include "common.h"
#include "output.h"
#include "scanfeat/io/config.h"
#include "scanfeat/math.h"
#include "slam_run.h"
#include "scanfeat/visualization/charts.h"
#include "scanfeat/visualization/landmark_renderer.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {

struct ReportOptions {
  std::vector<std::string> inputs;
  std::string dir;
  int images = 24;
  int threads = 1;
  double covariance_scale = 1.0;
  ParamOptions params;
  InputOptions input;
  bool slam = false;
  SlamOptions slam_options;  ///< the estimator's; inputs, outputs and parameters are the report's
};

struct ScanSummary {
  std::string source;
  int index = 0;
  std::string position;
  bool ok = true;
  std::string error;
  std::size_t lines = 0, circles = 0, ellipses = 0, real = 0, virt = 0, edges = 0;
  double time_us = 0.0;
  std::string image;  // relative path, or empty
};

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(pos);
  return k + 1 < v.size() ? v[k] + (pos - k) * (v[k + 1] - v[k]) : v.back();
}

// Pass 1: every scan's landmark counts and time.
int summarizeScans(const ReportOptions& o, const LandmarkParams& params,
                   const io::ReadOptions& read, const std::vector<std::string>& files,
                   std::vector<ScanSummary>& scans) {
  std::vector<ScanExtractor> ex(static_cast<std::size_t>(o.threads));
  for (auto& e : ex) e.setParams(params);
  BatchOptions bo;
  bo.threads = o.threads;
  bo.keep_going = o.input.keep_going;
  bo.preprocess = &params.preprocess;
  Progress progress(files);
  int failures = runBatch(
      files, read, bo,
      [&](int t, BatchItem& it) {
        ScanExtractor& e = ex[static_cast<std::size_t>(t)];
        it.status = extractInput(e, it.in, it.twist, it.landmarks, it.time_us);
        e.releaseLargeBuffers();  // one huge scan per worker would otherwise stay resident
      },
      [&](BatchItem& it) {
        ScanSummary sm;
        sm.source = it.in.source;
        sm.index = it.in.index;
        sm.position = it.in.position();
        sm.ok = it.status.ok();
        sm.error = it.status.message;
        const Landmarks& lm = it.landmarks;
        sm.lines = lm.lines.size();
        sm.circles = lm.circles.size();
        sm.ellipses = lm.ellipses.size();
        for (const auto& c : lm.corners) (c.type == CornerType::real ? sm.real : sm.virt)++;
        sm.edges = lm.edges.size();
        sm.time_us = it.time_us;
        if (!sm.ok) {
          reportError(sm.position, sm.error);
          ++failures;
        }
        scans.push_back(sm);
      },
      &progress);
  return failures;
}

// Pass 2: pictures of evenly spaced scans.
int renderPictures(const ReportOptions& o, const LandmarkParams& params,
                   const io::ReadOptions& read, const std::vector<std::string>& files,
                   std::vector<ScanSummary>& scans) {
  std::set<std::size_t> chosen;
  const std::size_t n = scans.size(),
                    k = std::min<std::size_t>(static_cast<std::size_t>(o.images), n);
  for (std::size_t i = 0; i < k; ++i) chosen.insert(k == 1 ? 0 : i * (n - 1) / (k - 1));
  RenderOptions ro;
  ro.covariance_scale = o.covariance_scale;
  LandmarkRenderer renderer(ro);
  ScanExtractor one;
  one.setParams(params);
  MotionTracker motion;
  std::size_t at = 0;
  bool render_failed = false;
  int failures = 0;
  std::set<std::string> picture_names;
  io::ReadOptions again = read;
  forEachScan(files, again, true, [&](io::ScanInput& in) {
    const auto twist = inputTwist(motion, in, params.preprocess);
    // Scans are matched by source and index, as pass 1 may have skipped bad ones.
    while (at < n && scans[at].source == in.source && scans[at].index < in.index) ++at;
    if (at >= n || scans[at].source != in.source || scans[at].index != in.index) return;
    const std::size_t idx = at++;
    if (render_failed || !chosen.count(idx) || !scans[idx].ok) return;
    Landmarks lm;
    double t_us;
    if (!extractInput(one, in, twist, lm, t_us).ok()) return;
    ScanView view;
    makeScanView(one.scan(), one.pipeline().segmentation(), lm, view);
    view.title = in.source + "  scan " + std::to_string(in.index);
    const std::string rel = "scans/" + pictureName(in, picture_names);
    Status r = writeReplacing((fs::path(o.dir) / rel).string(), [&](const std::string& where) {
      return renderer.render(view, where);
    });
    if (!r.ok()) {
      reportError((fs::path(o.dir) / rel).string(), r.message);
      render_failed = true;
      ++failures;
      return;
    }
    scans[idx].image = rel;
  });

  return failures;
}

// Per-scan series and totals of the scans that were processed.
struct ReportStats {
  std::vector<double> times;
  ChartSeries sl{"lines", {}, {}}, sc{"circles", {}, {}}, sr{"real corners", {}, {}},
      sv{"virtual corners", {}, {}}, se{"edges", {}, {}};
  double tot[6] = {0, 0, 0, 0, 0, 0};
};

ReportStats reportStats(const std::vector<ScanSummary>& scans) {
  ReportStats st;
  std::vector<double>& times = st.times;
  ChartSeries &sl = st.sl, &sc = st.sc, &sr = st.sr, &sv = st.sv, &se = st.se;
  double* tot = st.tot;
  const std::size_t n = scans.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ScanSummary& m = scans[i];
    if (!m.ok) continue;
    times.push_back(m.time_us);
    const double xi = static_cast<double>(i);
    sl.x.push_back(xi), sl.y.push_back(m.lines);
    sc.x.push_back(xi), sc.y.push_back(m.circles + m.ellipses);
    sr.x.push_back(xi), sr.y.push_back(m.real);
    sv.x.push_back(xi), sv.y.push_back(m.virt);
    se.x.push_back(xi), se.y.push_back(m.edges);
    tot[0] += m.lines, tot[1] += m.circles, tot[2] += m.ellipses, tot[3] += m.real,
        tot[4] += m.virt, tot[5] += m.edges;
  }
  return st;
}

// The charts; the names of those that could not be written go to chart_errors.
int writeCharts(const ReportOptions& o, ReportStats st, std::size_t n,
                std::vector<std::string>& chart_errors) {
  const std::vector<double>& times = st.times;
  ChartSeries &sl = st.sl, &sc = st.sc, &sr = st.sr, &sv = st.sv, &se = st.se;
  const double* tot = st.tot;
  int failures = 0;
  auto chart = [&](const std::string& name, const std::function<Status(const std::string&)>& draw) {
    const Status st = writeReplacing((fs::path(o.dir) / name).string(), draw);
    if (!st.ok()) {
      reportError((fs::path(o.dir) / name).string(), st.message);
      chart_errors.push_back(name);
      ++failures;
    }
  };
  ChartOptions co;
  // A running mean keeps the chart readable over thousands of scans.
  const int w = n > 200 ? 10 : 1;
  for (ChartSeries* c : {&sl, &sc, &sr, &sv, &se}) {
    std::vector<double> m(c->y.size());
    double acc = 0;
    for (std::size_t i = 0; i < c->y.size(); ++i) {
      acc += c->y[i];
      if (i >= static_cast<std::size_t>(w)) acc -= c->y[i - w];
      m[i] = acc / std::min<std::size_t>(i + 1, w);
    }
    c->y = m;
  }
  co.title = w > 1 ? "Landmarks per scan (running mean over 10 scans)" : "Landmarks per scan";
  co.x_label = "scan (in input order)";
  co.y_label = "count";
  co.width = 1000;
  chart("charts/counts.png", [&](const std::string& where) {
    return lineChart({sl, sc, sr, sv, se}, co, where);
  });
  co = ChartOptions();
  co.title = "Extraction time per scan";
  co.x_label = "time [us] (log scale)";
  co.log_x = true;
  co.y_label = "scans";
  chart("charts/time.png",
        [&](const std::string& where) { return histogramChart(times, 40, co, where); });
  co.log_x = false;
  co.title = "Landmarks in all scans";
  co.x_label = "";
  co.y_label = "count";
  chart("charts/totals.png", [&](const std::string& where) {
    return barChart({"lines", "circles", "ellipses", "real corners", "virtual corners", "edges"},
                    {tot[0], tot[1], tot[2], tot[3], tot[4], tot[5]}, co, where);
  });

  return failures;
}

// With several sources: a table of each source's counts and times, and each source's own
// landmarks-per-scan chart (charts/source-K.png), so that logs are not run together.
int perSourceSection(const ReportOptions& o, const std::vector<ScanSummary>& scans,
                     std::string& out) {
  std::vector<std::string> sources;
  for (const auto& m : scans)
    if (std::find(sources.begin(), sources.end(), m.source) == sources.end())
      sources.push_back(m.source);
  out.clear();
  if (sources.size() < 2) return 0;
  int failures = 0;
  std::ostringstream f, charts;
  char buf[512];
  f << "<h2>Per source</h2>\n<table><tr><th class=l>source</th><th>scans</th><th>failed</th>"
       "<th>lines</th><th>circles</th><th>ellipses</th><th>real corners</th>"
       "<th>virtual corners</th><th>edges</th><th>median [us]</th><th>p99 [us]</th></tr>\n";
  for (std::size_t k = 0; k < sources.size(); ++k) {
    std::vector<ScanSummary> mine;
    for (const auto& m : scans)
      if (m.source == sources[k]) mine.push_back(m);
    ReportStats st = reportStats(mine);
    const double good = static_cast<double>(st.times.size());
    const double* t = st.tot;
    auto per = [&](double v) { return good > 0 ? v / good : 0.0; };
    std::snprintf(buf, sizeof buf,
                  "<td>%zu</td><td>%zu</td><td>%.2f</td><td>%.2f</td><td>%.2f</td><td>%.2f</td>"
                  "<td>%.2f</td><td>%.2f</td><td>%.1f</td><td>%.1f</td>",
                  mine.size(), mine.size() - st.times.size(), per(t[0]), per(t[1]), per(t[2]),
                  per(t[3]), per(t[4]), per(t[5]), quantile(st.times, 0.5),
                  quantile(st.times, 0.99));
    f << "<tr><td class=l>" << html(sources[k]) << "</td>" << buf << "</tr>\n";
    const std::string name = "charts/source-" + std::to_string(k) + ".png";
    ChartOptions co;
    co.title = "Landmarks per scan: " + sources[k];
    co.x_label = "scan (in input order)";
    co.y_label = "count";
    co.width = 1000;
    const Status cs = writeReplacing((fs::path(o.dir) / name).string(), [&](const std::string& w) {
      return lineChart({st.sl, st.sc, st.sr, st.sv, st.se}, co, w);
    });
    if (cs.ok()) {
      charts << "<p><img src=\"" << name << "\" alt=\"" << html(sources[k]) << "\"></p>\n";
    } else {
      reportError((fs::path(o.dir) / name).string(), cs.message);
      ++failures;
    }
  }
  f << "</table>\n<p>Landmarks are per processed scan.</p>\n" << charts.str();
  out = f.str();
  return failures;
}

// The page itself.
std::string reportPage(const std::vector<std::string>& files, const std::vector<ScanSummary>& scans,
                       const ReportStats& st, const std::vector<std::string>& chart_errors,
                       const LandmarkParams& params, const std::string& per_source) {
  const std::vector<double>& times = st.times;
  const double* tot = st.tot;
  const std::size_t n = scans.size(), good = times.size();
  std::ostringstream f;
  char buf[512];
  f << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>scanfeat "
       "report</title>\n"
       "<style>body{font-family:sans-serif;margin:2em;color:#222;max-width:1300px}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px "
       "8px;text-align:right}"
       "th{background:#f0f0f0}td.l,th.l{text-align:left}img{border:1px solid #ddd}"
       ".gallery a{display:inline-block;margin:4px}pre{background:#f7f7f7;padding:1em;columns:3}"
       "tr.bad td{background:#fdd}</style></head><body>\n";
  f << "<h1>scanfeat report</h1>\n<p>Inputs:";
  for (const auto& in : files) f << " <code>" << html(in) << "</code>";
  std::snprintf(buf, sizeof buf, "</p>\n<p>%zu scans read, %zu processed, %zu failed.</p>\n", n,
                good, n - good);
  f << buf;
  f << "<h2>Landmarks</h2>\n<table><tr><th class=l>type</th><th>total</th><th>per scan</th></tr>\n";
  const char* names[6] = {"lines",        "circles",         "ellipses",
                          "real corners", "virtual corners", "edges"};
  for (int t = 0; t < 6; ++t) {
    std::snprintf(buf, sizeof buf, "<tr><td class=l>%s</td><td>%.0f</td><td>%.2f</td></tr>\n",
                  names[t], tot[t], good ? tot[t] / good : 0.0);
    f << buf;
  }
  f << "</table>\n<h2>Time per scan</h2>\n";
  double mean = 0;
  for (double t : times) mean += t;
  mean = good ? mean / good : 0.0;
  std::snprintf(
      buf, sizeof buf,
      "<table><tr><th>median [us]</th><th>p99 [us]</th><th>mean [us]</th><th>max [us]</th></tr>"
      "<tr><td>%.1f</td><td>%.1f</td><td>%.1f</td><td>%.1f</td></tr></table>\n"
      "<p>Building the scan (with any pre-processing) and the pipeline; reading excluded.</p>\n",
      quantile(times, 0.5), quantile(times, 0.99), mean, quantile(times, 1.0));
  f << buf;
  f << "<h2>Charts</h2>\n";
  for (const char* c : {"charts/counts.png", "charts/time.png", "charts/totals.png"})
    if (std::find(chart_errors.begin(), chart_errors.end(), c) == chart_errors.end())
      f << "<p><img src=\"" << c << "\" alt=\"" << c << "\"></p>\n";
  f << per_source;
  f << "<h2>Pictures</h2>\n<div class=gallery>\n";
  for (const auto& m : scans)
    if (!m.image.empty())
      f << "<a href=\"" << html(m.image) << "\"><img src=\"" << html(m.image)
        << "\" width=\"400\" alt=\"" << html(m.source) << " scan " << m.index << "\"></a>\n";
  f << "</div>\n<h2>Parameters</h2>\n<pre>" << html(io::paramsToYaml(params)) << "</pre>\n";
  f << "<h2>All scans</h2>\n<table><tr><th "
       "class=l>source</th><th>scan</th><th>lines</th><th>circles</th>"
       "<th>ellipses</th><th>real corners</th><th>virtual corners</th><th>edges</th><th>time "
       "[us]</th>"
       "<th class=l>picture</th></tr>\n";
  for (const auto& m : scans) {
    if (!m.ok) {
      f << "<tr class=bad><td class=l>" << html(m.source) << "</td><td>" << m.index
        << "</td><td class=l colspan=8>" << html(m.error) << "</td></tr>\n";
      continue;
    }
    std::snprintf(buf, sizeof buf,
                  "<td>%d</td><td>%zu</td><td>%zu</td><td>%zu</td><td>%zu</td><td>%zu</td><td>%zu</"
                  "td><td>%.1f</td>",
                  m.index, m.lines, m.circles, m.ellipses, m.real, m.virt, m.edges, m.time_us);
    f << "<tr><td class=l>" << html(m.source) << "</td>" << buf << "<td class=l>";
    if (!m.image.empty()) f << "<a href=\"" << html(m.image) << "\">picture</a>";
    f << "</td></tr>\n";
  }
  f << "</table>\n</body></html>\n";
  return f.str();
}

// The rows of one log's SLAM error table (errors.json of scanfeat slam) as HTML.
void slamTable(const nlohmann::json& source, std::ostream& f) {
  char buf[256];
  f << "<h3>" << html(source.value("source", ""))
    << "</h3>\n<table><tr><th class=l>method</th>"
       "<th>ATE position [m]</th><th>aligned [m]</th><th>ATE heading [deg]</th>";
  for (int d : {1, 5, 10}) f << "<th>RPE " << d << " [m, deg]</th>";
  f << "<th>pose NEES/dof</th><th>landmarks</th><th>duplicates</th><th>time [s]</th></tr>\n";
  for (const auto& m : source.value("methods", nlohmann::json::array())) {
    std::snprintf(buf, sizeof buf, "<td>%.3f</td><td>%.3f</td><td>%.2f</td>",
                  m.value("ate_position", 0.0), m.value("ate_position_aligned", 0.0),
                  rad2deg(m.value("ate_heading", 0.0)));
    f << "<tr><td class=l>" << html(m.value("method", "")) << "</td>" << buf;
    for (const auto& e : m.value("rpe", nlohmann::json::array())) {
      std::snprintf(buf, sizeof buf, "<td>%.3f ± %.3f, %.2f ± %.2f</td>",
                    e.value("trans_mean", 0.0), e.value("trans_std", 0.0),
                    rad2deg(e.value("rot_mean", 0.0)), rad2deg(e.value("rot_std", 0.0)));
      f << buf;
    }
    auto cell = [&](const char* key, const char* format) {
      if (!m.contains(key)) return std::string("<td>-</td>");
      std::snprintf(buf, sizeof buf, format, m[key].get<double>());
      return "<td>" + std::string(buf) + "</td>";
    };
    f << cell("pose_nees_per_dof", "%.2f") << cell("landmarks", "%.0f")
      << cell("duplicates", "%.0f") << cell("time_s", "%.3f") << "</tr>\n";
  }
  f << "</table>\n";
}

// With --slam: landmark SLAM over the inputs as scanfeat slam runs it, its outputs in DIR/slam/,
// and a section with each log's error table and the map. Returns the problems reported.
int slamSection(const ReportOptions& o, std::string& out) {
  out.clear();
  if (!o.slam) return 0;
  const fs::path dir = fs::path(o.dir) / "slam";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    reportError(dir.string(), "cannot create directory: " + ec.message());
    return 1;
  }
  SlamOptions so = o.slam_options;
  so.inputs = o.inputs;
  so.params = o.params;
  so.input = o.input;
  so.trajectory = (dir / "trajectory.jsonl").string();
  so.map = (dir / "map.json").string();
  so.errors = (dir / "errors.json").string();
  so.render = (dir / "map.png").string();
  // A previous report's outputs must not stand in for this run's.
  for (const auto& f : {so.trajectory, so.map, so.errors, so.render}) fs::remove(f, ec);
  std::ostringstream tables;  // the same figures go into the page
  const int rc = runSlam(so, tables);
  std::ostringstream f;
  f << "<h2>SLAM</h2>\n<p>Landmark SLAM over each log (<code>scanfeat slam</code>, back end "
    << html(so.backend) << ", " << html(so.association) << " association";
  if (!so.odometry_noise.empty())
    f << ", odometry synthesised from the log's poses with α = " << html(so.odometry_noise)
      << ", seed " << so.seed;
  f << "), against odometry alone and an ICP scan matcher. Outputs: "
       "<a href=\"slam/trajectory.jsonl\">trajectory</a>, <a href=\"slam/map.json\">map</a>, "
       "<a href=\"slam/errors.json\">errors</a>.</p>\n";
  nlohmann::json errors;
  std::ifstream in(so.errors);
  if (in) errors = nlohmann::json::parse(in, nullptr, false);
  if (errors.is_array())
    for (const auto& source : errors) slamTable(source, f);
  if (rc != 0)
    f << "<p class=bad>SLAM reported problems (the command's messages say which); the figures "
         "above cover what it could run.</p>\n";
  if (fs::exists(so.render))
    f << "<p><a href=\"slam/map.png\"><img src=\"slam/map.png\" width=\"800\" alt=\"SLAM "
         "map\"></a></p>\n";
  out = f.str();
  return rc != 0;
}

int runReport(const ReportOptions& o) {
  LandmarkParams params;
  io::ReadOptions read;
  Status s = buildSettings(o.params, o.input, params, read);
  if (s.ok() && (o.threads < 1 || o.threads > 256))
    s = Status::error(StatusCode::invalid_parameter, "--threads must lie in [1, 256]");
  if (s.ok() && o.images < 0)
    s = Status::error(StatusCode::invalid_parameter, "--images must be >= 0");
  if (s.ok() && o.slam) s = checkSlamOptions(o.slam_options);
  if (!s.ok()) return usageError(s);
  std::error_code ec;
  fs::create_directories(fs::path(o.dir) / "scans", ec);
  if (!ec) fs::create_directories(fs::path(o.dir) / "charts", ec);
  if (ec) {
    reportError(o.dir, "cannot create directory: " + ec.message());
    return 2;
  }
  std::vector<std::string> files;
  const int empty_dirs = expandInputs(o.inputs, files);

  std::vector<ScanSummary> scans;
  int failures = empty_dirs + summarizeScans(o, params, read, files, scans);
  if (scans.empty()) {
    reportError(o.dir, "no scan could be read; no report written");
    return 2;
  }
  failures += renderPictures(o, params, read, files, scans);
  const ReportStats st = reportStats(scans);
  std::vector<std::string> chart_errors;
  failures += writeCharts(o, st, scans.size(), chart_errors);
  std::string per_source;
  failures += perSourceSection(o, scans, per_source);
  std::string slam;
  failures += slamSection(o, slam);
  const std::size_t n = scans.size();
  const std::string page = (fs::path(o.dir) / "index.html").string();
  const Status written =
      replaceFileWith(page, reportPage(files, scans, st, chart_errors, params, per_source + slam));
  if (!written.ok()) {
    reportError(page, written.message);
    return 2;
  }
  std::cerr << "scanfeat: report of " << n << " scans in "
            << (fs::path(o.dir) / "index.html").string() << "\n";
  return failures ? 2 : 0;
}

}  // namespace

void setupReport(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "write a static HTML report (DIR/index.html with its pictures and charts)");
  cmd->add_option("inputs", o->inputs,
                  "PCD files, CARMEN logs, ROS bags, range files, or directories")
      ->required();
  cmd->add_option("-o,--output", o->dir, "report directory")->required();
  cmd->add_option("--images", o->images, "pictures of this many evenly spaced scans")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "scans processed in parallel")->capture_default_str();
  cmd->add_option("--covariance-scale", o->covariance_scale,
                  "draw covariance ellipses this many times larger")
      ->capture_default_str();
  cmd->add_flag("--slam", o->slam,
                "add a SLAM section: landmark SLAM over each log as scanfeat slam runs it, with "
                "its error table and map (outputs in DIR/slam/); the estimator options below "
                "are slam's");
  addSlamEstimatorOptions(*cmd, o->slam_options);
  o->params.add(*cmd);
  o->input.add(*cmd);
  cmd->callback([o]() {
    const int rc = runReport(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
