// SPDX-License-Identifier: BSD-3-Clause
// scanfeat evaluate: detections against simulated ground truth (the paper's Table I).
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "common.h"
#include "output.h"
#include "scanfeat/evaluation/evaluator.h"
#include "scanfeat/evaluation/segmentation_evaluator.h"
#include "scanfeat/io/json.h"
#include "scanfeat/number_list.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {

struct EvaluateOptions {
  std::string dir;
  std::string detections;
  std::string json_out;
  std::string segmenters;
  bool misses = false;
  std::string range;  // MIN,MAX [m]: count only the landmarks in this range band
  ParamOptions params;
};

// Detections and true landmarks near the band's limits are kept within this margin [m] (as
// detections, and as truth a detection may match without being a false positive), so that a
// landmark just inside the band is not a miss or a false positive because its estimate or its
// truth lies just outside.
constexpr double kRangeMargin = 1.0;

void restrictToBand(double lo, double hi, sim::GroundTruth& truth, Landmarks& det) {
  Landmarks near = truth.visible, acc = truth.acceptable;
  eval::keepWithinRange(near, lo - kRangeMargin, hi + kRangeMargin);
  eval::keepWithinRange(acc, lo - kRangeMargin, hi + kRangeMargin);
  auto append = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
  append(acc.lines, near.lines), append(acc.circles, near.circles);
  append(acc.ellipses, near.ellipses), append(acc.corners, near.corners);
  append(acc.edges, near.edges);
  eval::keepWithinRange(truth, lo, hi);
  truth.acceptable = acc;
  eval::keepWithinRange(det, lo - kRangeMargin, hi + kRangeMargin);
}

// Remembers everything evaluate reads (the simulated scans, the ground truth, the detections)
// and refuses a JSON output that is one of them.
bool guardInputs(const EvaluateOptions& o) {
  std::vector<std::string> inputs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(o.dir, ec)) inputs.push_back(e.path().string());
  if (!o.detections.empty()) inputs.push_back(o.detections);
  rememberInputs(inputs);
  if (!o.json_out.empty()) {
    const Status s = refuseInput(o.json_out);
    if (!s.ok()) {
      reportError(o.json_out, s.message);
      return false;
    }
  }
  return true;
}

// The detections of `scanfeat extract`, keyed by source file name.
bool readDetections(const std::string& path, std::map<std::string, Landmarks>& given) {
  std::ifstream in(path);
  if (!in) {
    reportError(path, "cannot open");
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    io::ScanRecord rec;
    Landmarks lm;
    Status s = io::fromJsonLine(line, rec, lm);
    if (!s.ok()) {
      reportError(path + ":" + std::to_string(n), s.message);
      return false;
    }
    given[rec.source] = lm;
  }
  return true;
}

// One ground-truth record; false when it is malformed (a field missing or of the wrong type).
bool parseTruth(const std::string& line, sim::GroundTruth& truth, std::string& file) {
  const auto j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("file") || !j["file"].is_string() ||
      !j.contains("visible") || !io::landmarksFromJson(j["visible"].dump(), truth.visible).ok() ||
      !io::landmarksFromJson(j.value("acceptable", nlohmann::json::object()).dump(),
                             truth.acceptable)
           .ok())
    return false;
  if (j.contains("marginal_edges") && j["marginal_edges"].is_array())
    for (const auto& v : j["marginal_edges"])
      truth.marginal_edges.push_back(v.is_number() && v.get<double>() != 0);
  if (j.contains("segments") && j["segments"].is_array())
    for (const auto& v : j["segments"]) {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer())
        return false;
      truth.segments.emplace_back(v[0].get<int>(), v[1].get<int>());
    }
  file = j["file"].get<std::string>();
  return true;
}

// The segmentation study's table: every listed segmenter against the ground-truth segments.
void printSegmentationTable(const std::vector<SegmenterParams::Kind>& kinds,
                            const std::vector<eval::SegmentationEvaluation>& seg_eval) {
  const double far = seg_eval.empty() ? 15.0 : seg_eval[0].farRange();
  std::cout << "| segmenter | GT segments | recovered | recovered < " << far
            << " m | recovered >= " << far
            << " m | over-segmented | under-segmented | breakpoint precision | "
               "breakpoint recall | segments / scan | time / scan [us] |\n";
  std::cout << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char buf[512];
  auto share = [](double v) {
    if (!std::isfinite(v)) return std::string("–");
    char b[16];
    std::snprintf(b, sizeof b, "%.3f", v);
    return std::string(b);
  };
  for (std::size_t m = 0; m < kinds.size(); ++m) {
    const auto& e = seg_eval[m];
    std::snprintf(buf, sizeof(buf),
                  "| %s | %ld | %.3f | %s | %s (%ld) | %.3f | %.3f | %.3f | %.3f | %.1f | %.2f |\n",
                  toString(kinds[m]), e.truthSegments(), e.recovered(),
                  share(e.recoveredNear()).c_str(), share(e.recoveredFar()).c_str(),
                  e.truthSegmentsFar(), e.overSegmented(), e.underSegmented(),
                  e.breakpointPrecision(), e.breakpointRecall(), e.segmentsPerScan(),
                  e.medianTimeUs());
    std::cout << buf;
  }
  std::cout << "\nScans: " << (kinds.empty() ? 0 : seg_eval[0].scans()) << "\n";
}

int runEvaluate(const EvaluateOptions& o) {
  const fs::path gt_path = fs::path(o.dir) / "ground_truth.jsonl";
  if (!guardInputs(o)) return 2;
  std::ifstream gt(gt_path);
  if (!gt) {
    reportError(gt_path.string(), "cannot open (run 'scanfeat simulate' first)");
    return 2;
  }
  // Detections given as a file, keyed by source file name; otherwise extracted here.
  std::map<std::string, Landmarks> given;
  if (!o.detections.empty() && !readDetections(o.detections, given)) return 2;
  LandmarkParams params;
  Status s = o.params.build(params);
  std::optional<std::pair<double, double>> band;
  if (s.ok() && !o.range.empty()) {
    double v[2] = {0, 0};
    const bool parsed = parseNumberList(o.range, 2, v);
    const double lo = v[0], hi = v[1];
    if (!parsed || !(lo >= 0 && hi > lo) || hi > 1e6)
      s = Status::error(StatusCode::invalid_parameter,
                        "--range wants MIN,MAX in metres (0 <= MIN < MAX), got '" + o.range + "'");
    else
      band = std::pair(lo, hi);
  }
  if (!s.ok()) return usageError(s);
  ScanExtractor ex;
  ex.setParams(params);
  eval::Evaluation evaluation;
  evaluation.setLogging(o.misses);
  // Segmentation study: every listed segmenter on the same scans.
  std::vector<SegmenterParams::Kind> kinds;
  if (!o.segmenters.empty()) {
    s = parseSegmenterList(o.segmenters, kinds);
    if (!s.ok()) return usageError(s);
  }
  std::vector<eval::SegmentationEvaluation> seg_eval(
      kinds.size(), eval::SegmentationEvaluation(params.segmenter.breakpoints.min_cluster_points,
                                                 params.segmenter.breakpoints.max_gap_beams));
  Scan scan;
  BreakpointSegmentation seg;
  std::string line;
  int lineno = 0, failures = 0;
  while (std::getline(gt, line)) {
    ++lineno;
    sim::GroundTruth truth;
    std::string file;
    if (!parseTruth(line, truth, file)) {
      reportError(gt_path.string() + ":" + std::to_string(lineno), "malformed ground-truth record");
      return 2;
    }
    if (!kinds.empty()) {
      failures +=
          forEachScan({(fs::path(o.dir) / file).string()}, {}, true, [&](io::ScanInput& in) {
            if (!in.cloud || !scanFromCloud(*in.cloud, scan, nullptr, &params.cloud).ok()) return;
            for (std::size_t m = 0; m < kinds.size(); ++m) {
              SegmenterParams sp = params.segmenter;
              sp.kind = kinds[m];
              const auto t0 = std::chrono::steady_clock::now();
              runSegmenter(scan, sp, params.noise, seg);
              const double t =
                  std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                      .count();
              seg_eval[m].add(scan, truth.segments, seg, t);
            }
          });
      continue;
    }
    Landmarks det;
    if (!o.detections.empty()) {
      auto it = given.find(file);
      if (it == given.end()) {
        reportError(o.detections, "no detections for " + file);
        ++failures;
        continue;
      }
      det = it->second;
    } else {
      bool got = false;
      failures +=
          forEachScan({(fs::path(o.dir) / file).string()}, {}, true, [&](io::ScanInput& in) {
            double t_us;
            Status st = extractInput(ex, in, std::nullopt, det, t_us);
            if (!st.ok()) {
              reportError(in.position(), st.message);
              ++failures;
              return;
            }
            got = true;
          });
      if (!got) continue;
    }
    if (band) restrictToBand(band->first, band->second, truth, det);
    evaluation.add(truth, det);
  }
  for (const auto& l : evaluation.log()) std::cout << l << "\n";
  if (!kinds.empty()) {
    printSegmentationTable(kinds, seg_eval);
    return failures ? 2 : 0;
  }
  std::cout << evaluation.table();
  if (!o.json_out.empty()) {
    const Status w = replaceFileWith(o.json_out, evaluation.json() + "\n");
    if (!w.ok()) {
      reportError(o.json_out, w.message);
      return 2;
    }
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupEvaluate(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "match landmarks to simulated ground truth and print Table I statistics");
  cmd->add_option("dir", o->dir, "directory written by 'scanfeat simulate'")->required();
  cmd->add_option("--detections", o->detections,
                  "JSON Lines from 'scanfeat extract' (default: extract here)");
  cmd->add_option("--json", o->json_out, "also write the statistics as JSON to this file");
  cmd->add_flag("--misses", o->misses, "list every missed landmark and false positive");
  cmd->add_option("--range", o->range,
                  "MIN,MAX [m]: count only landmarks this far from the sensor (a line by its "
                  "midpoint)");
  cmd->add_option(
      "--segmenters", o->segmenters,
      "compare segmenters instead (comma list of " + kindNames<SegmenterKind>() + ", or all)");
  o->params.add(*cmd);
  cmd->callback([o]() {
    const int rc = runEvaluate(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
