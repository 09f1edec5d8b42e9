// SPDX-License-Identifier: BSD-3-Clause
// scanfeat slam: landmark SLAM over a log (EKF or graph back end), with the errors of the
// trajectory against the log's poses, and odometry and an ICP scan matcher as baselines.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common.h"
#include "output.h"
#include "slam_run.h"
#include "scanfeat/number_list.h"
#include "scanfeat/slam/icp_odometry.h"
#include "scanfeat/slam/scan_matched_odometry.h"
#include "scanfeat/slam/landmark_slam.h"
#include "scanfeat/slam/map_quality.h"
#include "scanfeat/slam/trajectory_error.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/visualization/landmark_renderer.h"

namespace scanfeat {
namespace app {

namespace {

// One source's run: the estimator, the baselines and what the outputs need.
struct Run {
  std::string source;
  std::unique_ptr<slam::LandmarkSlam> slam;
  std::unique_ptr<slam::OdometrySynthesizer> synth;
  slam::IcpOdometry icp;
  bool have_reference = true, started = false, failed = false, odometry_is_pose = false;
  slam::Pose last_odometry = slam::Pose::Zero(), first_odometry = slam::Pose::Zero();
  slam::Pose start_pose = slam::Pose::Zero();
  std::vector<slam::Pose> reference, odometry, icp_poses;
  std::vector<Eigen::Matrix3d> cov;
  std::vector<int> scan, matched, added;
  std::vector<double> stamp;
  std::vector<slam::Pose> smoothed;
  double time_s = 0.0, icp_s = 0.0, smooth_s = 0.0;
  long scan_matched = 0;  // steps the estimator took from ICP (--motion icp)
};

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

nlohmann::json matrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

// A picture of the map: landmarks with their covariance ellipses in the world frame, the
// estimated trajectory as dots and the reference as a thin black path.
Landmarks mapAsLandmarks(const std::vector<slam::MapEntry>& map) {
  Landmarks lm;
  for (const auto& e : map) {
    const auto& m = e.landmark;
    switch (m.cls) {
      case slam::LandmarkClass::line: {
        LineSegment l;
        l.theta = m.mean.x(), l.d = m.mean.y();
        l.cov = e.cov.topLeftCorner<2, 2>();
        l.p0 = m.e0, l.p1 = m.e1;
        l.n = m.seen;
        lm.lines.push_back(l);
        break;
      }
      case slam::LandmarkClass::circle: {
        CircleSegment c;
        c.xc = m.mean.x(), c.yc = m.mean.y(), c.rho = m.mean.z();
        c.cov = e.cov.topLeftCorner<3, 3>();
        lm.circles.push_back(c);
        break;
      }
      case slam::LandmarkClass::edge: {
        Edge d;
        d.x = m.mean.x(), d.y = m.mean.y(), d.alpha = m.direction;
        d.cov.topLeftCorner<2, 2>() = e.cov.topLeftCorner<2, 2>();
        lm.edges.push_back(d);
        break;
      }
      default: {
        Corner c;
        c.type = m.cls == slam::LandmarkClass::real_corner ? CornerType::real
                                                           : CornerType::virtual_corner;
        c.x = m.mean.x(), c.y = m.mean.y(), c.alpha = m.direction;
        c.cov.topLeftCorner<2, 2>() = e.cov.topLeftCorner<2, 2>();
        lm.corners.push_back(c);
      }
    }
  }
  return lm;
}

struct Row {
  std::string method;
  slam::TrajectoryError err;
  double nees = -1.0;
  int landmarks = -1, duplicates = -1;
  double time_s = -1.0;
};

// The landmarks of a built-in scene in the world frame: every wall segment as a line, every
// vertex between two wall segments as a real corner, every circle.
std::vector<slam::MapLandmark> sceneLandmarks(const sim::Scene& scene) {
  std::vector<slam::MapLandmark> out;
  for (const auto& pl : scene.polylines) {
    const std::size_t n = pl.segments();
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d a = pl.a(k), b = pl.b(k);
      const Eigen::Vector2d dir = (b - a).normalized(), nrm(-dir.y(), dir.x());
      slam::MapLandmark l;
      l.cls = slam::LandmarkClass::line;
      l.mean = slam::normaliseLine(Eigen::Vector3d(std::atan2(nrm.y(), nrm.x()), nrm.dot(a), 0.0));
      l.e0 = a, l.e1 = b;
      out.push_back(l);
      if (pl.closed || k + 1 < n) {
        slam::MapLandmark c;
        c.cls = slam::LandmarkClass::real_corner;
        c.mean = Eigen::Vector3d(b.x(), b.y(), 0.0);
        c.e0 = c.e1 = b;
        out.push_back(c);
      }
    }
  }
  for (const auto& c : scene.circles) {
    slam::MapLandmark l;
    l.cls = slam::LandmarkClass::circle;
    l.mean = Eigen::Vector3d(c.centre.x(), c.centre.y(), c.radius);
    l.e0 = l.e1 = c.centre;
    out.push_back(l);
  }
  return out;
}

// The map against the scene's landmarks, per class.
nlohmann::json printMapError(const slam::MapError& e, std::ostream& os) {
  nlohmann::json j = nlohmann::json::array();
  os << "\nMap against the scene (matched within 0.3 m):\n\n"
     << "| class | map landmarks | matched | mean abs. error | NEES/dof "
        "|\n|---|---:|---:|---|---:|\n";
  for (int c = 0; c < slam::kLandmarkClasses; ++c) {
    const auto& pc = e.per_class[c];
    if (!pc.landmarks) continue;
    const auto cls = static_cast<slam::LandmarkClass>(c);
    std::string err;
    if (cls == slam::LandmarkClass::line)
      err = fmt("%.3f deg, ", rad2deg(pc.mean_abs_error(0))) + fmt("%.4f m", pc.mean_abs_error(1));
    else
      err = fmt("%.4f m, ", pc.mean_abs_error(0)) + fmt("%.4f m", pc.mean_abs_error(1)) +
            (cls == slam::LandmarkClass::circle ? fmt(", %.4f m", pc.mean_abs_error(2)) : "");
    os << "| " << slam::toString(cls) << " | " << pc.landmarks << " | " << pc.matched << " | "
       << err << " | " << fmt("%.2f", pc.nees) << " |\n";
    j.push_back({{"class", slam::toString(cls)},
                 {"landmarks", pc.landmarks},
                 {"matched", pc.matched},
                 {"nees_per_dof", pc.nees}});
  }
  return j;
}

void printTable(const std::string& source, const std::vector<Row>& rows, std::ostream& os) {
  os << "\n"
     << source << ": " << rows.front().err.poses << " poses\n\n"
     << "| method | ATE position [m] | aligned [m] | ATE heading [deg] | RPE 1 [m, deg] | RPE 5 "
        "[m, deg] | "
        "RPE 10 [m, deg] | pose NEES/dof | landmarks | duplicates | time [s] |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rows) {
    os << "| " << r.method << " | " << fmt("%.3f", r.err.ate_position) << " | "
       << fmt("%.3f", r.err.ate_position_aligned) << " | "
       << fmt("%.2f", rad2deg(r.err.ate_heading)) << " | ";
    for (const auto& e : r.err.relative)
      os << fmt("%.3f", e.trans_mean) << " ± " << fmt("%.3f", e.trans_std) << ", "
         << fmt("%.2f", rad2deg(e.rot_mean)) << " ± " << fmt("%.2f", rad2deg(e.rot_std)) << " | ";
    os << (r.nees >= 0 ? fmt("%.2f", r.nees) : "-") << " | "
       << (r.landmarks >= 0 ? std::to_string(r.landmarks) : "-") << " | "
       << (r.duplicates >= 0 ? std::to_string(r.duplicates) : "-") << " | "
       << (r.time_s >= 0 ? fmt("%.3f", r.time_s) : "-") << " |\n";
  }
}

nlohmann::json errorJson(const Row& r) {
  nlohmann::json j;
  j["method"] = r.method;
  j["poses"] = r.err.poses;
  j["ate_position"] = r.err.ate_position;
  j["ate_heading"] = r.err.ate_heading;
  j["ate_position_aligned"] = r.err.ate_position_aligned;
  for (const auto& e : r.err.relative)
    j["rpe"].push_back({{"delta", e.delta},
                        {"pairs", e.pairs},
                        {"trans_mean", e.trans_mean},
                        {"trans_std", e.trans_std},
                        {"rot_mean", e.rot_mean},
                        {"rot_std", e.rot_std}});
  if (r.nees >= 0) j["pose_nees_per_dof"] = r.nees;
  if (r.landmarks >= 0) j["landmarks"] = r.landmarks;
  if (r.duplicates >= 0) j["duplicates"] = r.duplicates;
  if (r.time_s >= 0) j["time_s"] = r.time_s;
  return j;
}

// The command's settings: landmark parameters, read options, SLAM parameters and the noise of
// synthesised odometry.
Status slamSettings(const SlamOptions& o, LandmarkParams& params, io::ReadOptions& read,
                    slam::SlamParams& sp, slam::OdometryNoise& synth_noise,
                    slam::ScanMatchParams& match) {
  Status s = buildSettings(o.params, o.input, params, read);
  if (s.ok() && !slam::backendFromName(o.backend, sp.backend))
    s = Status::error(StatusCode::invalid_parameter, "--backend must be ekf or graph");
  if (s.ok() && !slam::strategyFromName(o.association, sp.association.strategy))
    s = Status::error(StatusCode::invalid_parameter, "--association must be nn or jcbb");
  if (s.ok() && !o.odometry_noise.empty())
    s = slam::parseOdometryNoise(o.odometry_noise, synth_noise);
  if (s.ok()) sp.odometry = synth_noise;
  if (s.ok() && !o.odometry_model.empty())
    s = slam::parseOdometryNoise(o.odometry_model, sp.odometry);
  if (s.ok()) {
    std::vector<std::string> names;
    std::stringstream list(o.use);
    for (std::string item; std::getline(list, item, ',');) names.push_back(item);
    s = slam::setObservedTypes(names, sp.observations);
    if (!s.ok()) s.message = "--use: " + s.message;
  }
  if (s.ok() && !o.model_error.empty()) {
    double v[3] = {0, 0, 0};
    const bool parsed = parseNumberList(o.model_error, 3, v);
    const double th = v[0], d = v[1], pt = v[2];
    if (!parsed || !(th >= 0 && d >= 0 && pt >= 0) || th > 90 || d > 10 || pt > 10)
      s = Status::error(
          StatusCode::invalid_parameter,
          "--model-error wants THETA_DEG,D_M,POINT_M (each >= 0), got '" + o.model_error + "'");
    sp.observations.model_sigma_theta = deg2rad(th);
    sp.observations.model_sigma_d = d;
    sp.observations.model_sigma_point = pt;
  }
  if (s.ok() && !(o.min_line_stability >= 0 && o.min_line_stability < 1))
    s = Status::error(StatusCode::invalid_parameter, "--min-line-stability must lie in [0, 1)");
  sp.observations.line_min_stability = o.min_line_stability;
  sim::Scene scene;
  if (s.ok() && !o.scene.empty() && !sim::sceneByName(o.scene, scene))
    s = Status::error(StatusCode::invalid_parameter, "--scene: unknown scene '" + o.scene + "'");
  sp.graph.optimise_every = o.optimise_every;
  sp.graph.window = o.window;
  sp.graph.loss = o.loss;
  sp.smooth = o.smooth;
  if (s.ok() && o.smooth && sp.backend != slam::BackendKind::ekf)
    s = Status::error(StatusCode::invalid_parameter,
                      "--smooth is for --backend ekf (the graph's trajectory is smoothed already)");
  if (s.ok() && o.motion != "odometry" && o.motion != "icp")
    s = Status::error(StatusCode::invalid_parameter, "--motion must be odometry or icp");
  if (s.ok() && !o.scan_match_noise.empty())
    s = slam::parseScanMatchNoise(o.scan_match_noise, match.noise);
  match.min_inlier_share = o.scan_match_inliers;
  if (s.ok() && !(o.scan_match_inliers >= 0 && o.scan_match_inliers <= 1))
    s = Status::error(StatusCode::invalid_parameter, "--scan-match-inliers must lie in [0, 1]");
  if (s.ok()) s = match.validate();
  if (s.ok()) s = sp.validate();
  return s;
}

// The trajectory, map, error table and picture of every run; returns the problems reported.
int writeOutputs(const SlamOptions& o, const slam::SlamParams& sp,
                 std::vector<std::unique_ptr<Run>>& runs, std::ostream& table) {
  int failures = 0;
  std::ostringstream traj;
  nlohmann::json maps = nlohmann::json::array(), errors = nlohmann::json::array();
  std::vector<slam::Pose> render_est, render_ref;
  std::vector<slam::MapEntry> render_map;
  for (auto& r : runs) {
    if (!r->started) continue;
    const auto t0 = std::chrono::steady_clock::now();
    r->slam->finish();
    const auto t1 = std::chrono::steady_clock::now();
    r->time_s += std::chrono::duration<double>(t1 - t0).count();
    if (o.smooth) {
      r->smoothed = r->slam->smooth();
      r->smooth_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    const std::vector<slam::Pose> est = r->slam->trajectory();
    for (std::size_t k = 0; k < est.size() && k < r->scan.size(); ++k) {
      nlohmann::json j;
      j["source"] = r->source;
      j["scan"] = r->scan[k];
      if (std::isfinite(r->stamp[k])) j["stamp"] = r->stamp[k];
      j["pose"] = {est[k].x(), est[k].y(), est[k].z()};
      j["cov"] = matrixJson(r->cov[k]);
      if (k < r->smoothed.size())
        j["smoothed_pose"] = {r->smoothed[k].x(), r->smoothed[k].y(), r->smoothed[k].z()};
      j["matched"] = r->matched[k];
      j["new"] = r->added[k];
      traj << j.dump() << "\n";
    }
    const std::vector<slam::MapEntry> map = r->slam->map();
    const int dups = slam::countDuplicates(map, sp.association);
    nlohmann::json mj;
    mj["source"] = r->source;
    mj["backend"] = o.backend;
    mj["landmarks"] = nlohmann::json::array();
    for (const auto& e : map) {
      nlohmann::json l;
      l["type"] = slam::toString(e.landmark.cls);
      const int dim = slam::dimension(e.landmark.cls);
      for (int k = 0; k < dim; ++k) l["params"].push_back(e.landmark.mean(k));
      l["cov"] = matrixJson(e.cov);
      l["seen"] = e.landmark.seen;
      if (e.landmark.cls == slam::LandmarkClass::line)
        l["extent"] = {{e.landmark.e0.x(), e.landmark.e0.y()},
                       {e.landmark.e1.x(), e.landmark.e1.y()}};
      mj["landmarks"].push_back(l);
    }
    maps.push_back(mj);
    if (render_est.empty()) {
      render_est = est;
      render_map = map;
      if (r->have_reference) render_ref = r->reference;
    }
    if (!o.reference || !r->have_reference) continue;
    std::vector<Row> rows(1);
    rows[0].method = "odometry";
    rows[0].err = slam::trajectoryError(r->odometry, r->reference);
    if (o.icp) {
      Row icp;
      icp.method = "ICP (pcl::IterativeClosestPoint)";
      icp.err = slam::trajectoryError(r->icp_poses, r->reference);
      icp.time_s = r->icp_s;
      rows.push_back(icp);
    }
    Row mine;
    mine.method = std::string(o.backend) + " (" + o.association +
                  (o.motion == "icp" ? ", ICP steps " + std::to_string(r->scan_matched) + " of " +
                                           std::to_string(r->scan.size() - 1)
                                     : std::string()) +
                  ")";
    mine.err = slam::trajectoryError(est, r->reference);
    mine.nees = o.backend == "ekf" ? slam::poseNees(est, r->cov, r->reference) : -1.0;
    mine.landmarks = static_cast<int>(map.size());
    mine.duplicates = dups;
    mine.time_s = r->time_s;
    rows.push_back(mine);
    if (!r->smoothed.empty()) {
      Row sm;
      sm.method = mine.method + " smoothed";
      sm.err = slam::trajectoryError(r->smoothed, r->reference);
      sm.time_s = r->time_s + r->smooth_s;
      rows.push_back(sm);
    }
    printTable(r->source, rows, table);
    nlohmann::json ej;
    ej["source"] = r->source;
    if (o.motion == "icp") ej["scan_matched_steps"] = r->scan_matched;
    for (const auto& row : rows) ej["methods"].push_back(errorJson(row));
    if (!o.scene.empty()) {
      sim::Scene scene;
      sim::sceneByName(o.scene, scene);
      ej["map"] = printMapError(slam::mapError(map, sceneLandmarks(scene)), table);
    }
    errors.push_back(ej);
  }
  auto write = [&](const std::string& path, const std::string& text) {
    if (path.empty()) return;
    const Status w = replaceFileWith(path, text);
    if (!w.ok()) reportError(path, w.message), ++failures;
  };
  write(o.trajectory, traj.str());
  write(o.map, maps.dump(1) + "\n");
  write(o.errors, errors.dump(1) + "\n");
  if (!o.render.empty() && !render_est.empty()) {
    ScanView view;
    for (const auto& p : render_est) view.points.push_back(p.head<2>());
    view.segment.assign(view.points.size(), 0);
    view.landmarks = mapAsLandmarks(render_map);
    for (std::size_t k = 1; k < render_ref.size(); ++k) {
      LineSegment l;
      l.p0 = render_ref[k - 1].head<2>(), l.p1 = render_ref[k].head<2>();
      view.ghosts.lines.push_back(l);
    }
    view.ghost_label = "reference trajectory";
    view.points_label = "estimated trajectory, a dot per scan";
    view.title = runs.front()->source + ": map (" + o.backend +
                 ") with 95 % ellipses; dots: estimated trajectory";
    RenderOptions ro;
    ro.width = 1600, ro.height = 1200;
    LandmarkRenderer renderer(ro);
    const Status w = writeReplacing(
        o.render, [&](const std::string& where) { return renderer.render(view, where); });
    if (!w.ok()) reportError(o.render, w.message), ++failures;
  }
  return failures;
}

}  // namespace

Status checkSlamOptions(const SlamOptions& o) {
  LandmarkParams params;
  io::ReadOptions read;
  slam::SlamParams sp;
  slam::OdometryNoise synth_noise;
  slam::ScanMatchParams match;
  return slamSettings(o, params, read, sp, synth_noise, match);
}

int runSlam(const SlamOptions& o, std::ostream& table) {
  LandmarkParams params;
  io::ReadOptions read;
  slam::SlamParams sp;
  slam::OdometryNoise synth_noise;
  slam::ScanMatchParams match;
  Status s = slamSettings(o, params, read, sp, synth_noise, match);
  const bool scan_matched_motion = o.motion == "icp";
  const bool synthesise = !o.odometry_noise.empty();
  if (!s.ok()) return usageError(s);
  std::vector<std::string> files;
  const int empty_dirs = expandInputs(o.inputs, files);
  for (const auto& out : {o.trajectory, o.map, o.render, o.errors})
    if (!out.empty()) {
      const Status r = refuseInput(out);
      if (!r.ok()) {
        reportError(out, r.message);
        return 2;
      }
    }
  ScanExtractor ex;
  ex.setParams(params);
  MotionTracker motion;
  std::vector<std::unique_ptr<Run>> runs;
  Run* run = nullptr;
  int failures = empty_dirs;
  std::vector<Eigen::Vector2d> points;
  failures += forEachScan(files, read, o.input.keep_going, [&](io::ScanInput& in) {
    if (!run || run->source != in.source) {
      runs.emplace_back(new Run);
      run = runs.back().get();
      run->source = in.source;
      run->slam.reset(new slam::LandmarkSlam(sp));
      if (synthesise) run->synth.reset(new slam::OdometrySynthesizer(synth_noise, o.seed));
    }
    if (run->failed) return;
    const bool has_pose = in.polar() && in.record.pose.has_value();
    const bool has_odometry = in.polar() && in.record.odometry.has_value();
    // Odometry comes from the log, or is synthesised from its poses.
    std::string why;
    if (synthesise && !has_pose)
      why = "has no poses to synthesise odometry from (--odometry-noise needs a log with poses)";
    else if (!synthesise && !has_odometry)
      why = has_pose ? "has no odometry; synthesise it from the poses with --odometry-noise "
                       "A1,A2,A3,A4"
                     : "has no odometry and no poses: landmark SLAM needs one of them";
    // Corrected logs (Radish) repeat the corrected pose in the odometry fields: that is no
    // odometry, and using it would report the reference against itself.
    if (why.empty() && !synthesise && has_pose) {
      const auto &p = *in.record.pose, &q = *in.record.odometry;
      const bool same = std::abs(p[0] - q[0]) < 1e-9 && std::abs(p[1] - q[1]) < 1e-9 &&
                        std::abs(p[2] - q[2]) < 1e-9;
      run->odometry_is_pose = (run->scan.empty() || run->odometry_is_pose) && same;
      if (run->odometry_is_pose && run->scan.size() == 1)
        why =
            "repeats its poses in the odometry fields (a corrected log): synthesise odometry "
            "with --odometry-noise A1,A2,A3,A4";
    }
    if (!why.empty()) {
      reportError(in.position(), "scan " + std::to_string(in.index) + " " + why);
      run->failed = true;
      ++failures;
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto twist = inputTwist(motion, in, params.preprocess);
    Landmarks lm;
    double t_us = 0.0;
    Status st = extractInput(ex, in, twist, lm, t_us);
    if (!st.ok()) {
      // A scan that cannot be read gives no landmarks: the step is a prediction.
      reportError(in.position(), st.message);
      ++failures;
      lm.clear();
    }
    slam::Pose odo;
    if (synthesise) {
      const auto& p = *in.record.pose;
      odo = run->synth->next(slam::Pose(p[0], p[1], p[2]));
    } else {
      const auto& p = *in.record.odometry;
      odo = slam::Pose(p[0], p[1], p[2]);
    }
    if (has_pose) {
      const auto& p = *in.record.pose;
      run->reference.emplace_back(p[0], p[1], p[2]);
    } else {
      run->have_reference = false;
    }
    // ICP of this scan against the previous one, seeded by odometry: the baseline, and with
    // --motion icp the estimator's motion.
    if (!run->started) {
      run->start_pose = has_pose ? run->reference.front() : odo;
      run->first_odometry = odo;
    }
    const slam::Pose odometry_delta = slam::between(run->last_odometry, odo);
    double icp_s = 0.0;
    if ((o.icp && o.reference) || scan_matched_motion) {
      const auto t1 = std::chrono::steady_clock::now();
      const Scan& sc = ex.scan();
      points.resize(sc.readings());
      for (std::size_t k = 0; k < points.size(); ++k) points[k] = Eigen::Vector2d(sc.x[k], sc.y[k]);
      if (!run->started)
        run->icp.start(points, run->start_pose), run->icp_poses.push_back(run->start_pose);
      else
        run->icp_poses.push_back(run->icp.next(points, odometry_delta));
      icp_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      run->icp_s += icp_s;
    }
    slam::ScanUpdate up;
    if (!run->started) {
      run->slam->start(run->start_pose);
      run->slam->addScan(slam::OdometryStep(), lm, up);
    } else if (scan_matched_motion) {
      slam::ScanMatch sm = slam::lastMatch(run->icp);
      sm.converged = sm.converged && st.ok();  // else ICP saw the previous scan
      const slam::MotionEstimate m = slam::scanMatchedStep(odometry_delta, sp.odometry, sm, match);
      run->scan_matched += m.scan_matched;
      run->slam->addScan(m.delta, m.cov, lm, up);
    } else {
      run->slam->addScan(slam::odometryStep(run->last_odometry, odo), lm, up);
    }
    // The baseline's time is its own; the estimator's includes ICP when ICP is its motion.
    run->time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
                   (scan_matched_motion ? 0.0 : icp_s);
    // Odometry alone, from the same start.
    run->odometry.push_back(
        slam::compose(run->start_pose, slam::between(run->first_odometry, odo)));
    run->started = true;
    run->last_odometry = odo;
    run->cov.push_back(up.cov);
    run->scan.push_back(in.index);
    run->matched.push_back(up.matched);
    run->added.push_back(up.added);
    run->stamp.push_back(in.record.stamp.value_or(std::nan("")));
  });

  failures += writeOutputs(o, sp, runs, table);
  return failures ? 2 : 0;
}

void addSlamEstimatorOptions(CLI::App& cmd, SlamOptions& o) {
  cmd.add_option("--backend", o.backend, "ekf or graph")
      ->check(CLI::IsMember({"ekf", "graph"}))
      ->capture_default_str();
  cmd.add_option("--association", o.association, "nn (nearest neighbour) or jcbb")
      ->check(CLI::IsMember({"nn", "jcbb"}))
      ->capture_default_str();
  cmd.add_option("--odometry-noise", o.odometry_noise,
                 "A1,A2,A3,A4: synthesise odometry from the log's poses with this noise (the "
                 "poses become the reference)");
  cmd.add_option("--odometry-model", o.odometry_model,
                 "A1,A2,A3,A4: the odometry noise the estimator assumes (default: "
                 "--odometry-noise, else 0.01,0.001,0.01,0.001)");
  cmd.add_option("--seed", o.seed, "seed of the synthesised odometry")->capture_default_str();
  cmd.add_option("--motion", o.motion,
                 "the estimator's motion: odometry, or icp (each step scan-matched against the "
                 "previous scan where that agrees with odometry)")
      ->check(CLI::IsMember({"odometry", "icp"}))
      ->capture_default_str();
  cmd.add_option("--scan-match-noise", o.scan_match_noise,
                 "XY_M,XY_PER_M,THETA_DEG,THETA_PER_RAD: standard deviations of a scan-matched "
                 "step, floor and per metre / radian moved (default 0.04,0.03,0.5,0.03)");
  cmd.add_option("--scan-match-inliers", o.scan_match_inliers,
                 "the share of a scan's points within 10 cm of the previous scan's after a match "
                 "below which the match is not used")
      ->capture_default_str();
  cmd.add_option("--optimise-every", o.optimise_every, "graph: scans between solves")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd.add_option("--window", o.window, "graph: poses a solve moves (0 = all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--loss", o.loss, "graph: robust loss on observations")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
  cmd.add_flag("--smooth", o.smooth,
               "ekf: also re-estimate the trajectory after the run from every step and "
               "observation (a row of the error table, smoothed_pose in the trajectory)");
  cmd.add_option("--model-error", o.model_error,
                 "THETA_DEG,D_M,POINT_M: model error (standard deviations) added to every "
                 "observation's covariance (default 0,0,0)");
  cmd.add_option("--use", o.use, "the landmark types that SLAM observes")->capture_default_str();
  cmd.add_option("--min-line-stability", o.min_line_stability,
                 "observe only the lines whose stability score (line_quality.h) is at least this")
      ->capture_default_str();
}

void setupSlam(CLI::App& app) {
  auto o = std::make_shared<SlamOptions>();
  CLI::App* cmd = app.add_subcommand(
      "slam", "landmark SLAM over a log: trajectory, map, and the errors against the log's poses");
  cmd->add_option("inputs", o->inputs, "logs (CARMEN, bags) or directories of them")->required();
  addSlamEstimatorOptions(*cmd, *o);
  cmd->add_option("-o,--output", o->trajectory, "trajectory, one JSON object per scan")->required();
  cmd->add_option("--map", o->map, "the map's landmarks as JSON");
  cmd->add_option("--render", o->render, "a PNG of the map and trajectories");
  cmd->add_option("--errors", o->errors, "the error table as JSON");
  cmd->add_flag("--reference,!--no-reference", o->reference,
                "errors against the log's poses (on where every scan has one)");
  cmd->add_flag("--icp,!--no-icp", o->icp, "run the ICP baseline for the error table");
  cmd->add_option("--scene", o->scene,
                  "a simulated log's scene (floor, ...): the map's errors against its landmarks");
  o->params.add(*cmd);
  o->input.add(*cmd);
  cmd->callback([o]() {
    const int rc = runSlam(*o, std::cout);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
