// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Landmark SLAM over logs, as `scanfeat slam` runs it; `scanfeat report --slam` runs the same.
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common.h"

namespace scanfeat {
namespace app {

struct SlamOptions {
  std::vector<std::string> inputs;
  std::string backend = "ekf", association = "jcbb";
  std::string motion = "odometry";  // or "icp": scan-matched steps (scan_matched_odometry.h)
  std::string scan_match_noise;
  double scan_match_inliers = 0.6;
  std::string odometry_noise, odometry_model;
  unsigned seed = 1;
  std::string trajectory, map, render, errors;
  bool reference = true, icp = true;
  int optimise_every = 10, window = 0;
  std::string loss = "huber";
  bool smooth = false;  // ekf: also the trajectory re-estimated after the run
  std::string use = "lines,corners,virtual-corners,circles";
  std::string model_error;
  double min_line_stability = 0.0;  // observe only lines that score at least this
  std::string scene;
  ParamOptions params;
  InputOptions input;
};

/// The estimator's options (back end, association, odometry, observations) on `cmd`.
void addSlamEstimatorOptions(CLI::App& cmd, SlamOptions& o);

/// The options' problem, if any (a usage error), before anything is read.
Status checkSlamOptions(const SlamOptions& o);

/// Run SLAM over o.inputs and write the outputs o names; the error tables (Markdown) go to
/// `table`. Returns the command's exit status (2 after any problem, each reported).
int runSlam(const SlamOptions& o, std::ostream& table);

}  // namespace app
}  // namespace scanfeat
