// SPDX-License-Identifier: BSD-3-Clause
// scanfeat segment: a scan segmenter alone, as JSON Lines or as a summary table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "common.h"
#include "output.h"
#include "scanfeat/io/json.h"

namespace scanfeat {
namespace app {

namespace {

struct SegmentOptions {
  std::vector<std::string> inputs;
  std::string output;
  std::string segmenter = "abd";
  bool summary = false;
  bool timing = true;
  ParamOptions params;
  InputOptions input;
};

struct MethodSummary {
  long scans = 0, segments = 0;
  std::vector<int> lengths;  // readings per segment
  std::vector<double> times;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

int runSegment(const SegmentOptions& o) {
  LandmarkParams params;
  io::ReadOptions read;
  std::vector<SegmenterParams::Kind> kinds;
  Status s = buildSettings(o.params, o.input, params, read);
  if (s.ok()) s = parseSegmenterList(o.segmenter, kinds);
  if (!s.ok()) return usageError(s);
  std::vector<std::string> files;
  const int empty_dirs = expandInputs(o.inputs, files);
  OutputFile out;
  if (!out.open(o.output)) return 2;
  installInterruptHandler();
  std::vector<MethodSummary> sum(kinds.size());
  ScanExtractor builder;
  builder.setParams(params);
  MotionTracker motion;
  BreakpointSegmentation seg;
  int failures = empty_dirs;
  failures += forEachScan(
      files, read, o.input.keep_going,
      [&](io::ScanInput& in) {
        Status st = buildInputScan(builder, in, inputTwist(motion, in, params.preprocess));
        const Scan& scan = builder.scan();
        for (std::size_t m = 0; m < kinds.size() && st.ok(); ++m) {
          SegmenterParams sp = params.segmenter;
          sp.kind = kinds[m];
          st = sp.validate(scan.angle_increment);
          if (!st.ok()) break;
          const auto t0 = std::chrono::steady_clock::now();
          runSegmenter(scan, sp, params.noise, seg);
          const double t =
              std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                  .count();
          MethodSummary& ms = sum[m];
          ++ms.scans;
          ms.segments += static_cast<long>(seg.clusters.size());
          ms.times.push_back(t);
          for (const auto& c : seg.clusters) ms.lengths.push_back(c.size());
          if (o.summary) continue;
          nlohmann::json j;
          j["source"] = io::toValidUtf8(in.source);
          j["scan"] = in.index;
          if (kinds.size() > 1) j["segmenter"] = toString(kinds[m]);
          if (o.timing) j["time_us"] = t;
          nlohmann::json segs = nlohmann::json::array();
          for (const auto& c : seg.clusters)
            segs.push_back({scan.inputBeam(scan.beam[c.first]), scan.inputBeam(scan.beam[c.last])});
          j["segments"] = std::move(segs);
          out.write(j.dump() + '\n');
        }
        if (!st.ok()) {
          reportError(in.position(), st.message);
          ++failures;
        }
      },
      [&out] { return out.failed() || interrupted(); });
  if (o.summary) {
    out.write(
        "| segmenter | scans | segments / scan | readings per segment: median | p10 | p90 | time / "
        "scan [us]: median | p99 |\n");
    out.write("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    char buf[512];
    for (std::size_t m = 0; m < kinds.size(); ++m) {
      const MethodSummary& ms = sum[m];
      std::vector<double> len(ms.lengths.begin(), ms.lengths.end());
      std::snprintf(buf, sizeof(buf), "| %s | %ld | %.1f | %.0f | %.0f | %.0f | %.2f | %.2f |\n",
                    toString(kinds[m]), ms.scans, ms.scans ? double(ms.segments) / ms.scans : 0.0,
                    percentile(len, 0.5), percentile(len, 0.1), percentile(len, 0.9),
                    percentile(ms.times, 0.5), percentile(ms.times, 0.99));
      out.write(buf);
    }
  }
  if (!out.close()) return 2;
  if (interrupted()) {
    reportError(out.name(), "interrupted: the output ends with the last complete scan");
    return 130;  // as extract
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupSegment(CLI::App& app) {
  auto o = std::make_shared<SegmentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "segment", "run a scan segmenter alone; JSON Lines {source, scan, time_us, segments}");
  cmd->add_option("inputs", o->inputs, "PCD files, CARMEN logs, ROS bags, or directories of them")
      ->required();
  cmd->add_option("-o,--output", o->output, "output file; stdout if omitted");
  cmd->add_option("--segmenter", o->segmenter,
                  kindNames<SegmenterKind>() + ", a comma list, or all")
      ->capture_default_str();
  cmd->add_flag("!--no-timing", o->timing, "leave time_us out of the output");
  cmd->add_flag("--summary", o->summary,
                "print a table per segmenter (segments per scan, lengths, time) instead");
  o->params.add(*cmd, false);
  o->input.add(*cmd);
  cmd->callback([o]() {
    const int rc = runSegment(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
