// SPDX-License-Identifier: BSD-3-Clause
// scanfeat render: a picture of one scan and its landmarks.
#include <iostream>
#include <memory>

#include "common.h"
#include "output.h"
#include "scanfeat/visualization/landmark_renderer.h"

namespace scanfeat {
namespace app {

namespace {

struct RenderCmdOptions {
  std::vector<std::string> inputs;
  std::string output;
  long scan = 0;
  int width = 1200, height = 900;
  double covariance_scale = 1.0;
  bool no_legend = false;
  ParamOptions params;
  InputOptions input;
};

int runRender(const RenderCmdOptions& o) {
  LandmarkParams params;
  io::ReadOptions read;
  Status s = buildSettings(o.params, o.input, params, read);
  if (s.ok() && o.scan < 0) s = Status::error(StatusCode::invalid_parameter, "--scan must be >= 0");
  if (!s.ok()) return usageError(s);
  std::vector<std::string> files;
  const int empty_dirs = expandInputs(o.inputs, files);
  s = refuseInput(o.output);
  if (!s.ok()) {
    reportError(o.output, s.message);
    return 2;
  }
  ScanExtractor ex;
  ex.setParams(params);
  RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  ro.covariance_scale = o.covariance_scale;
  ro.legend = !o.no_legend;
  LandmarkRenderer renderer(ro);
  MotionTracker motion;
  long seen = 0;
  bool done = false;
  int failures = empty_dirs;
  failures += forEachScan(files, read, o.input.keep_going, [&](io::ScanInput& in) {
    const auto twist = inputTwist(motion, in, params.preprocess);
    if (done || seen++ != o.scan) return;
    done = true;
    Landmarks lm;
    double t_us = 0;
    Status st = extractInput(ex, in, twist, lm, t_us);
    if (!st.ok()) {
      reportError(in.position(), st.message);
      ++failures;
      return;
    }
    ScanView view;
    makeScanView(ex.scan(), ex.pipeline().segmentation(), lm, view);
    view.title = in.source + "  scan " + std::to_string(in.index);
    st = writeReplacing(o.output,
                        [&](const std::string& where) { return renderer.render(view, where); });
    if (!st.ok()) {
      reportError(o.output, st.message);
      ++failures;
      return;
    }
    std::cerr << "scanfeat: " << o.output << ": " << view.title << ", " << lm.size()
              << " landmarks\n";
  });
  if (!done) {
    reportError(o.inputs.front(), "there is no scan " + std::to_string(o.scan) +
                                      " (the inputs hold " + std::to_string(seen) + ")");
    return 2;
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupRender(CLI::App& app) {
  auto o = std::make_shared<RenderCmdOptions>();
  CLI::App* cmd =
      app.add_subcommand("render", "draw one scan with its landmarks into a PNG (off-screen)");
  cmd->add_option("inputs", o->inputs,
                  "PCD files, CARMEN logs, ROS bags, range files, or directories")
      ->required();
  cmd->add_option("-o,--output", o->output, "PNG file to write")->required();
  cmd->add_option("--scan", o->scan, "which scan, counting from 0 over all inputs in order")
      ->capture_default_str();
  cmd->add_option("--width", o->width, "picture width [px]")->capture_default_str();
  cmd->add_option("--height", o->height, "picture height [px]")->capture_default_str();
  cmd->add_option("--covariance-scale", o->covariance_scale,
                  "draw covariance ellipses this many times larger")
      ->capture_default_str();
  cmd->add_flag("--no-legend", o->no_legend, "leave the legend out");
  o->params.add(*cmd);
  o->input.add(*cmd);
  cmd->callback([o]() {
    const int rc = runRender(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
