// SPDX-License-Identifier: BSD-3-Clause
// scanfeat simulate: ray-cast scans of a built-in scene with ground truth.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common.h"
#include "scanfeat/io/carmen.h"
#include "scanfeat/io/json.h"
#include "scanfeat/io/pcd.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"
#include "scanfeat/slam/odometry.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {

struct SimulateOptions {
  std::string scene = "laboratory";
  std::string out_dir;
  int scans = 0;
  int beams = 361;
  double fov_deg = 180.0;
  double max_range = 0.0;
  double sigma_range = 0.01;
  double sigma_bearing = 0.0;
  double dropout = 0.0;
  double mixed = 0.0;
  unsigned seed = 1;
  bool carmen = false;
  std::string odometry_noise = "0.01,0.001,0.01,0.001";
};

// One FLASER line: the ranges (no return as 81.91, the logs' code), the true sensor pose, the
// odometry pose and a timestamp.
std::string flaserLine(const sim::SimulatedScan& s, const slam::Pose& odo, double stamp) {
  std::ostringstream os;
  os << std::fixed << "FLASER " << s.ranges.size();
  os.precision(4);
  for (double r : s.ranges) os << ' ' << (std::isfinite(r) ? r : 81.91);
  os.precision(6);
  os << ' ' << s.pose.x << ' ' << s.pose.y << ' ' << s.pose.theta << ' ' << odo.x() << ' '
     << odo.y() << ' ' << odo.z() << ' ' << stamp << " simulator " << stamp << '\n';
  return os.str();
}

int runSimulate(const SimulateOptions& o) {
  sim::Scene scene;
  if (!sim::sceneByName(o.scene, scene)) {
    std::ostringstream os;
    os << "unknown scene '" << o.scene << "'; known:";
    for (const auto& n : sim::sceneNames()) os << " " << n;
    std::cerr << "scanfeat: " << os.str() << "\n";
    return 2;
  }
  sim::SensorModel sensor;
  sensor.beams = o.beams;
  sensor.fov = deg2rad(o.fov_deg);
  sensor.max_range = o.max_range > 0 ? o.max_range : scene.max_range;
  sensor.sigma_range = o.sigma_range;
  sensor.sigma_bearing = o.sigma_bearing;
  sensor.dropout_probability = o.dropout;
  sensor.mixed_pixel_probability = o.mixed;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  std::ofstream gt(fs::path(o.out_dir) / "ground_truth.jsonl");
  if (!gt) {
    reportError(o.out_dir, "cannot create ground_truth.jsonl");
    return 2;
  }
  slam::OdometryNoise noise;
  if (o.carmen) {
    const Status ns = slam::parseOdometryNoise(o.odometry_noise, noise);
    if (!ns.ok()) return usageError(ns);
    if (o.fov_deg != 180.0 ||
        (o.beams != 181 && o.beams != 361 && o.beams != 180 && o.beams != 360)) {
      std::cerr << "scanfeat: --carmen writes FLASER lines: 180, 181, 360 or 361 beams over "
                   "180 deg\n";
      return 2;
    }
  }
  std::ofstream log;
  if (o.carmen) {
    log.open(fs::path(o.out_dir) / "scans.log");
    if (!log) {
      reportError(o.out_dir, "cannot create scans.log");
      return 2;
    }
  }
  slam::OdometrySynthesizer odometry(noise, o.seed);
  sim::Simulator simulator(scene, sensor, o.seed);
  const int n = o.scans > 0 ? o.scans : static_cast<int>(scene.trajectory.size());
  for (int k = 0; k < n; ++k) {
    const sim::Pose2& pose = scene.trajectory[k % scene.trajectory.size()];
    const sim::SimulatedScan s = simulator.scan(pose);
    std::ostringstream name;
    name << "scan_" << std::setw(4) << std::setfill('0') << k << ".pcd";
    const std::string path = (fs::path(o.out_dir) / name.str()).string();
    io::LaserScanRecord rec;
    rec.ranges = s.ranges;
    rec.angle_min = s.angle_min;
    rec.angle_increment = s.angle_increment;
    pcl::PointCloud<PointLaser> cloud;
    io::recordToCloud(rec, cloud);
    Status st = io::writeScanPcd(path, cloud);
    if (!st.ok()) {
      reportError(path, st.message);
      return 2;
    }
    nlohmann::json j;
    j["file"] = name.str();
    j["scan"] = k;
    j["scene"] = scene.name;
    j["pose"] = {pose.x, pose.y, pose.theta};
    j["visible"] = nlohmann::json::parse(io::landmarksToJson(s.truth.visible));
    j["acceptable"] = nlohmann::json::parse(io::landmarksToJson(s.truth.acceptable));
    j["marginal_edges"] = s.truth.marginal_edges;
    j["segments"] = s.truth.segments;
    gt << j.dump() << '\n';
    if (o.carmen)
      log << flaserLine(s, odometry.next(slam::Pose(pose.x, pose.y, pose.theta)), 0.1 * k);
  }
  std::cerr << "scanfeat: wrote " << n << " scans of scene '" << scene.name << "' to " << o.out_dir
            << "\n";
  if (o.carmen && !log) {
    reportError((fs::path(o.out_dir) / "scans.log").string(), "write failed");
    return 2;
  }
  return gt ? 0 : 2;
}

}  // namespace

void setupSimulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd =
      app.add_subcommand("simulate", "ray-cast scans of a built-in scene, with ground truth");
  std::string scenes;
  for (const auto& n : sim::sceneNames()) scenes += (scenes.empty() ? "" : ", ") + n;
  cmd->add_option("--scene", o->scene, scenes)->capture_default_str();
  cmd->add_option("-o,--output", o->out_dir,
                  "output directory (scan_NNNN.pcd + ground_truth.jsonl)")
      ->required();
  cmd->add_option("--scans", o->scans, "number of scans (default: one per trajectory pose)");
  cmd->add_option("--beams", o->beams, "beams per scan")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000000));
  cmd->add_option("--fov-deg", o->fov_deg, "field of view [deg]")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 360.0));
  cmd->add_option("--max-range", o->max_range,
                  "maximum range [m] (default: the scene's, 8 m indoors, 30 m on the street)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sigma-range", o->sigma_range, "range noise [m]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--sigma-bearing", o->sigma_bearing, "bearing jitter [rad]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--dropout", o->dropout, "probability that a return is lost")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--mixed-pixels", o->mixed, "probability of a mixed pixel at a depth jump")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_flag("--carmen", o->carmen,
                "also write scans.log: CARMEN FLASER lines with the true pose and noisy odometry "
                "(for scanfeat slam)");
  cmd->add_option("--odometry-noise", o->odometry_noise,
                  "A1,A2,A3,A4 of the odometry motion model for scans.log")
      ->capture_default_str();
  cmd->callback([o]() {
    const int rc = runSimulate(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
