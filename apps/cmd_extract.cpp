// SPDX-License-Identifier: BSD-3-Clause
// scanfeat extract: landmarks of scans as JSON Lines, optionally with a picture of each scan.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "batch.h"
#include "common.h"
#include "output.h"
#include "scanfeat/io/config.h"
#include "scanfeat/io/json.h"
#include "scanfeat/visualization/landmark_renderer.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {

struct ExtractOptions {
  std::vector<std::string> inputs;
  std::string output;
  bool print_config = false;
  bool timing = true;
  bool line_quality = false;
  int threads = 1;
  std::string render_dir;
  int render_every = 1;
  double covariance_scale = 1.0;
  ParamOptions params;
  InputOptions input;
};

int runExtract(const ExtractOptions& opt) {
  LandmarkParams params;
  io::ReadOptions read;
  Status s = buildSettings(opt.params, opt.input, params, read);
  if (s.ok() && (opt.threads < 1 || opt.threads > 256))
    s = Status::error(StatusCode::invalid_parameter, "--threads must lie in [1, 256]");
  if (s.ok() && opt.render_every < 1)
    s = Status::error(StatusCode::invalid_parameter, "--render-every must be >= 1");
  if (!s.ok()) return usageError(s);
  if (opt.print_config) {
    std::cout << io::paramsToYaml(params);
    return 0;
  }
  const bool render = !opt.render_dir.empty();
  if (render) {
    std::error_code ec;
    fs::create_directories(opt.render_dir, ec);
    if (ec) {
      reportError(opt.render_dir, "cannot create directory: " + ec.message());
      return 2;
    }
  }
  std::vector<std::string> files;
  const int empty_dirs = expandInputs(opt.inputs, files);
  OutputFile out;
  if (!out.open(opt.output)) return 2;

  std::vector<ScanExtractor> ex(static_cast<std::size_t>(opt.threads));
  for (auto& e : ex) e.setParams(params);
  RenderOptions ro;
  ro.covariance_scale = opt.covariance_scale;
  LandmarkRenderer renderer(ro);
  bool render_failed = false;
  std::set<std::string> picture_names;
  int failures = empty_dirs;
  BatchOptions bo;
  bo.threads = opt.threads;
  bo.keep_going = opt.input.keep_going;
  bo.preprocess = &params.preprocess;
  Progress progress(files);
  long emitted = 0;
  auto work = [&](int t, BatchItem& it) {
    ScanExtractor& e = ex[static_cast<std::size_t>(t)];
    it.status = extractInput(e, it.in, it.twist, it.landmarks, it.time_us);
    if (!it.status.ok()) {
      e.releaseLargeBuffers();
      return;
    }
    io::ScanRecord rec;
    rec.source = it.in.source;
    rec.scan = it.in.index;
    rec.stamp = it.in.record.stamp;
    rec.pose = it.in.record.pose;
    rec.frame_id = it.in.record.frame_id;
    if (it.in.polar()) rec.intensities = &it.in.record.intensities;
    rec.beams = static_cast<int>(e.scan().beams());
    rec.time_us = it.time_us;
    rec.timing = opt.timing;
    rec.line_quality = opt.line_quality;
    io::appendJsonLine(rec, it.landmarks, it.text);
    it.text += '\n';
    if (render && it.in.index % opt.render_every == 0) {
      makeScanView(e.scan(), e.pipeline().segmentation(), it.landmarks, it.view);
      it.view.title = it.in.source + "  scan " + std::to_string(it.in.index);
    }
    e.releaseLargeBuffers();  // one huge scan per worker would otherwise stay resident
  };
  auto emit = [&](BatchItem& it) {
    ++emitted;
    if (!it.status.ok()) {
      reportError(it.in.position(), it.status.message);
      ++failures;
      return;
    }
    out.write(it.text);
    if (render && !render_failed && it.in.index % opt.render_every == 0) {
      const std::string png =
          (fs::path(opt.render_dir) / pictureName(it.in, picture_names)).string();
      Status r = writeReplacing(
          png, [&](const std::string& where) { return renderer.render(it.view, where); });
      if (!r.ok()) {
        reportError(png, r.message);
        render_failed = true;  // the same reason would repeat for every scan
        ++failures;
      }
    }
  };
  bo.stop = [&out] { return out.failed() || interrupted(); };
  installInterruptHandler();
  failures += runBatch(files, read, bo, work, emit, &progress);
  if (!out.close()) return 2;
  if (interrupted()) {
    reportError(out.name(), "interrupted: the output ends with the last complete scan (" +
                                std::to_string(emitted) + " scans written)");
    return 130;
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupExtract(CLI::App& app) {
  auto opt = std::make_shared<ExtractOptions>();
  CLI::App* cmd = app.add_subcommand(
      "extract", "extract landmarks from scans (files or directories) as JSON Lines");
  cmd->add_option("inputs", opt->inputs,
                  "PCD files, CARMEN logs, ROS bags, range files, or directories of them");
  cmd->add_option("-o,--output", opt->output, "output file (JSON Lines); stdout if omitted");
  cmd->add_flag("!--no-timing", opt->timing,
                "leave time_us out of the output (the same input then gives the same bytes)");
  cmd->add_flag("--line-quality", opt->line_quality,
                "give each line its quality figure and stability score (\"quality\")");
  cmd->add_flag("--print-config", opt->print_config,
                "print the effective configuration as YAML and exit");
  cmd->add_option("--threads", opt->threads, "scans processed in parallel (output order is kept)")
      ->capture_default_str();
  cmd->add_option("--render", opt->render_dir,
                  "also write a picture of every scan into this directory (<source>-<scan>.png)");
  cmd->add_option("--render-every", opt->render_every,
                  "with --render: only every n-th scan of each source")
      ->capture_default_str();
  cmd->add_option("--covariance-scale", opt->covariance_scale,
                  "with --render: draw covariance ellipses this many times larger")
      ->capture_default_str();
  opt->params.add(*cmd);
  opt->input.add(*cmd);
  cmd->callback([opt]() {
    if (opt->inputs.empty() && !opt->print_config) throw CLI::RequiredError("inputs");
    const int rc = runExtract(*opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
