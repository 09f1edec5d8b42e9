// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/landmark_slam.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scanfeat/slam/ekf_slam.h"
#include "scanfeat/slam/map_quality.h"

namespace scanfeat {
namespace slam {

Status SlamParams::validate() const {
  Status s = association.validate();
  if (s.ok()) s = odometry.validate();
  if (s.ok()) s = graph.validate();
  if (s.ok() && !(confirm_sightings >= 1 && confirm_sightings <= 100))
    s = Status::error(StatusCode::invalid_parameter, "confirm sightings must be in [1, 100]");
  if (s.ok() && !(tentative_scans >= 1 && tentative_scans <= 1000))
    s = Status::error(StatusCode::invalid_parameter, "tentative scans must be in [1, 1000]");
  if (s.ok()) s = smoother.validate();
  if (s.ok() && !(observations.line_min_stability >= 0 && observations.line_min_stability < 1))
    s = Status::error(StatusCode::invalid_parameter, "line minimum stability must lie in [0, 1)");
  return s;
}

LandmarkSlam::LandmarkSlam(const SlamParams& params)
    : params_(params), index_(params.association.line_sample_spacing) {
  const Status s = params.validate();
  if (!s.ok()) throw std::invalid_argument(s.message);
  smoother_ = TrajectorySmoother(params.smoother);
  if (params.backend == BackendKind::graph)
    backend_.reset(new GraphBackend(params.graph));
  else
    backend_.reset(new EkfBackend());
}

LandmarkSlam::~LandmarkSlam() = default;

void LandmarkSlam::start(const Pose& pose, const Eigen::Matrix3d& cov) {
  backend_->start(pose, cov);
  map_.clear();
  tentative_.clear();
  smoother_.start();
  smoothed_.clear();
  index_ = LandmarkIndex(params_.association.line_sample_spacing);
  started_ = true;
  scan_ = 0;
}

namespace {

// The shape of a new landmark in the world frame: a line's extent on the line, a point's place.
MapLandmark shapeOf(const Observation& o, const Pose& pose, const Eigen::Vector3d& mean) {
  MapLandmark m;
  m.cls = o.cls;
  m.mean = mean;
  m.seen = 1;
  m.direction = wrapAngle(o.direction + pose.z());
  if (o.cls == LandmarkClass::line) {
    m.e0 = footOnLine(mean, toParent(pose, o.p0));
    m.e1 = footOnLine(mean, toParent(pose, o.p1));
  } else {
    m.e0 = m.e1 = mean.head<2>();
  }
  return m;
}

}  // namespace

namespace {

// A line's extent grown to cover the segment a-b as well (both taken onto the line).
void span(MapLandmark& m, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d n(std::cos(m.mean.x()), std::sin(m.mean.x())), u(-n.y(), n.x());
  const Eigen::Vector2d f = m.mean.y() * n;
  double t[4] = {u.dot(m.e0 - f), u.dot(m.e1 - f), u.dot(a - f), u.dot(b - f)};
  const double lo = *std::min_element(t, t + 4), hi = *std::max_element(t, t + 4);
  m.e0 = f + lo * u;
  m.e1 = f + hi * u;
}

}  // namespace

void LandmarkSlam::extend(MapLandmark& m, const Observation& o, const Pose& pose) const {
  if (m.cls != LandmarkClass::line) {
    m.e0 = m.e1 = m.mean.head<2>();
    return;
  }
  span(m, toParent(pose, o.p0), toParent(pose, o.p1));
}

void LandmarkSlam::refresh(int id) {
  MapLandmark& m = map_[id];
  m.mean = backend_->landmark(id);
  if (m.cls == LandmarkClass::line) {
    // Keep the extent on the moved line.
    m.e0 = footOnLine(m.mean, m.e0);
    m.e1 = footOnLine(m.mean, m.e1);
  } else {
    m.e0 = m.e1 = m.mean.head<2>();
  }
}

void LandmarkSlam::refreshAll() {
  for (std::size_t k = 0; k < map_.size(); ++k) refresh(static_cast<int>(k));
}

void LandmarkSlam::addScan(const OdometryStep& odometry, const Landmarks& landmarks,
                           ScanUpdate& out) {
  if (!started_) start(Pose::Zero());
  if (scan_ > 0) {
    backend_->predict(odometry, stepCovariance(odometry, params_.odometry));
    if (params_.smooth)
      smoother_.addMotion(applyStep(Pose::Zero(), odometry),
                          relativePoseCovariance(odometry, params_.odometry));
  }
  observe(landmarks, out);
}

void LandmarkSlam::addScan(const Pose& delta, const Eigen::Matrix3d& delta_cov,
                           const Landmarks& landmarks, ScanUpdate& out) {
  if (!delta.allFinite() || !delta_cov.allFinite())
    throw std::invalid_argument("the motion step or its covariance is not finite");
  if (!started_) start(Pose::Zero());
  if (scan_ > 0) {
    backend_->predictRelative(delta, delta_cov);
    if (params_.smooth) smoother_.addMotion(delta, delta_cov);
  }
  observe(landmarks, out);
}

void LandmarkSlam::observe(const Landmarks& landmarks, ScanUpdate& out) {
  out = ScanUpdate();
  makeObservations(landmarks, params_.observations, obs_);
  out.observations = static_cast<int>(obs_.size());
  const Pose pose = backend_->pose();
  associate(
      obs_, pose, backend_->poseCovariance(), map_, index_,
      [this](const std::vector<int>& ids) { return backend_->jointCovariance(ids); },
      params_.association, out.association);
  std::vector<Observation> matched;
  std::vector<int> ids;
  for (std::size_t i = 0; i < obs_.size(); ++i)
    if (out.association.match[i] >= 0) {
      matched.push_back(obs_[i]);
      ids.push_back(out.association.match[i]);
    }
  out.matched = static_cast<int>(matched.size());
  if (!matched.empty()) {
    backend_->update(matched, ids);
    if (params_.smooth)
      for (std::size_t k = 0; k < matched.size(); ++k) smoother_.addObservation(matched[k], ids[k]);
    // Every landmark is correlated with the pose: all of them moved.
    refreshAll();
    const Pose updated = backend_->pose();
    for (std::size_t k = 0; k < matched.size(); ++k) {
      MapLandmark& m = map_[ids[k]];
      ++m.seen;
      extend(m, matched[k], updated);
      index_.update(ids[k], m);
    }
    mergeDuplicates(ids);
  }
  handleUnmatched(obs_, out.association.match, out);
  if (backend_->endScan()) {
    refreshAll();
    index_.rebuild(map_);
  }
  out.pose = backend_->pose();
  out.cov = backend_->poseCovariance();
  ++scan_;
}

void LandmarkSlam::handleUnmatched(const std::vector<Observation>& obs,
                                   const std::vector<int>& match, ScanUpdate& out) {
  const Pose pose = backend_->pose();
  const Eigen::Matrix3d pose_cov = backend_->poseCovariance();
  std::vector<char> taken(tentative_.size(), 0);
  std::vector<Tentative> fresh;
  std::vector<std::size_t> confirmed;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (match[i] >= 0) continue;
    const Observation& o = obs[i];
    const int dim = o.dim();
    const double gate = gateThreshold(dim, params_.association.gate_probability);
    // The closest tentative of the class that passes the gate (pose and tentative taken as
    // independent: a generous gate, as the tentative's covariance includes the pose's).
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < tentative_.size(); ++t) {
      const Tentative& tv = tentative_[t];
      if (taken[t] || tv.obs.cls != o.cls) continue;
      MapLandmark ml = tv.shape;
      ml.mean = tv.mean;
      // Lines must also overlap, points face alike (the map's shape rule).
      if (!shapeCompatible(o, pose, ml, params_.association)) continue;
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3 + dim, 3 + dim);
      C.topLeftCorner<3, 3>() = pose_cov;
      C.bottomRightCorner(dim, dim) = tv.cov.topLeftCorner(dim, dim);
      const double d2 = individualDistance(o, pose, ml, C);
      if (d2 < gate && d2 < best_d2) best = static_cast<int>(t), best_d2 = d2;
    }
    Eigen::Vector3d l;
    const Eigen::Matrix3d cov = sightingCovariance(o, pose, pose_cov, &l);
    if (best >= 0) {
      Tentative& tv = tentative_[best];
      taken[best] = 1;
      ++tv.sightings;
      if (params_.smooth) tv.earlier.emplace_back(tv.last_scan, tv.obs);
      tv.last_scan = scan_;
      tv.obs = o;
      MapLandmark shape = shapeOf(o, pose, l);
      if (o.cls == LandmarkClass::line) {
        shape.e0 = tv.shape.e0, shape.e1 = tv.shape.e1;
        extend(shape, o, pose);
      }
      tv.shape = shape;
      tv.mean = l;
      tv.cov = cov;
      if (tv.sightings >= params_.confirm_sightings) confirmed.push_back(best);
      continue;
    }
    Tentative tv;
    tv.obs = o;
    tv.mean = l;
    tv.cov = cov;
    tv.shape = shapeOf(o, pose, l);
    tv.sightings = 1;
    tv.last_scan = scan_;
    // The first scan's pose is the map's frame, known exactly: what it sees enters the map at
    // once, so that the map is tied to that pose rather than to the next one's odometry.
    if (params_.confirm_sightings <= 1 || scan_ == 0) {
      tentative_.push_back(tv);
      taken.push_back(1);
      confirmed.push_back(tentative_.size() - 1);
    } else {
      fresh.push_back(tv);
    }
  }
  // Confirmed tentatives enter the map, initialised from their latest sighting (this scan).
  // For an estimator that cannot revise its updates (the EKF), not when the map already holds
  // the landmark: a duplicate splits the landmark's later sightings and grows the state. (A
  // graph with a robust loss keeps its tentatives: measured on the shared logs, neither leaving
  // them out nor adding them as observations of the held landmark lowered its errors.)
  for (std::size_t t : confirmed) {
    Tentative& tv = tentative_[t];
    const int dup = scan_ > 0 && !backend_->revisesObservations() ? mapDuplicate(tv, pose) : -1;
    if (dup >= 0) {
      ++map_[dup].seen;
      tv.sightings = -1;
      if (params_.smooth) {
        for (const auto& [at, o] : tv.earlier) smoother_.addObservation(o, dup, at);
        smoother_.addObservation(tv.obs, dup);
      }
      continue;
    }
    const int id = backend_->add(tv.obs);
    if (params_.smooth) {
      for (const auto& [at, o] : tv.earlier) smoother_.addObservation(o, id, at);
      smoother_.addObservation(tv.obs, id);
    }
    MapLandmark m = tv.shape;
    m.mean = backend_->landmark(id);
    m.seen = tv.sightings;
    if (static_cast<int>(map_.size()) <= id) map_.resize(id + 1);
    map_[id] = m;
    refresh(id);
    index_.update(id, map_[id]);
    tv.sightings = -1;  // removed below
    ++out.added;
  }
  std::vector<Tentative> keep;
  for (auto& tv : tentative_)
    if (tv.sightings > 0 && scan_ - tv.last_scan < params_.tentative_scans)
      keep.push_back(std::move(tv));
  for (auto& tv : fresh) keep.push_back(std::move(tv));
  tentative_.swap(keep);
  out.tentative = static_cast<int>(tentative_.size());
}

// A map landmark that tentative tv duplicates (map_quality.h, the rule the map is scored by),
// or -1. Its sightings failed the association gates, whose covariance is the joint one; the sum
// here (tv's covariance holds the pose's) is wider, so a landmark the map holds is not entered
// twice while one that differs by more than both uncertainties still is.
int LandmarkSlam::mapDuplicate(const Tentative& tv, const Pose& pose) const {
  const AssociationParams& p = params_.association;
  observationSearchPoints(tv.obs, pose, p.line_sample_spacing, search_points_);
  index_.query(search_points_, p.search_radius, candidates_);
  MapLandmark candidate = tv.shape;
  candidate.mean = tv.mean;
  int best = -1;
  double best_d2 = gateThreshold(dimension(candidate.cls), p.gate_probability);
  for (int id : candidates_) {
    if (id >= static_cast<int>(map_.size()) || map_[id].merged) continue;
    const double d2 =
        duplicateDistance(map_[id], backend_->landmarkCovariance(id), candidate, tv.cov, p);
    if (d2 < best_d2) best = id, best_d2 = d2;
  }
  return best;
}

namespace {
// Merging cannot be undone, so the test is stricter than association's gate (0.999): measured
// on the floor and the shared logs, 0.999 merged distinct landmarks on one log (orebro, seed 1:
// ATE 1.5 -> 7.5 m), 0.95 did not and left the floor's maps with 0-1 duplicates.
constexpr double kMergeGateProbability = 0.95;
}  // namespace

// Landmarks that two map landmarks turned out to be, once the estimates have moved them
// together (a loop closed, a pose corrected): a landmark observed in this scan and one that
// overlaps it and agrees with it by the chi-square gate on their difference with its joint
// covariance become one, by the estimator's exact constraint that they are equal. The one seen
// more often is kept.
void LandmarkSlam::mergeDuplicates(const std::vector<int>& observed) {
  if (!backend_->mergesLandmarks()) return;
  const AssociationParams& p = params_.association;
  bool merged = false;
  for (int id : observed) {
    if (map_[id].merged) continue;
    const MapLandmark& m = map_[id];
    landmarkSearchPoints(m, p.line_sample_spacing, search_points_);
    index_.query(search_points_, p.search_radius, candidates_);
    const double gate = gateThreshold(dimension(m.cls), kMergeGateProbability);
    for (int other : candidates_) {
      if (other == id || other >= static_cast<int>(map_.size()) || map_[other].merged) continue;
      if (!sameShape(map_[id], map_[other], p)) continue;
      if (!(backend_->landmarkDistance(id, other) < gate)) continue;
      const bool keep_id = map_[id].seen >= map_[other].seen;
      const int keep = keep_id ? id : other, drop = keep_id ? other : id;
      if (!backend_->merge(keep, drop)) continue;
      if (params_.smooth) smoother_.mergeLandmarks(keep, drop);
      MapLandmark& k = map_[keep];
      MapLandmark& d = map_[drop];
      k.seen += d.seen;
      if (k.cls == LandmarkClass::line) {
        refresh(keep);
        span(k, d.e0, d.e1);  // the kept extent covers both
      }
      d.merged = true;
      merged = true;
      if (drop == id) break;
    }
  }
  if (!merged) return;
  refreshAll();
  index_.rebuild(map_);  // without the merged ones
}

std::vector<MapEntry> LandmarkSlam::map() const {
  std::vector<MapEntry> out;
  for (std::size_t k = 0; k < map_.size(); ++k) {
    if (map_[k].merged) continue;
    MapEntry e;
    e.landmark = map_[k];
    e.landmark.mean = backend_->landmark(static_cast<int>(k));
    e.cov = backend_->landmarkCovariance(static_cast<int>(k));
    out.push_back(std::move(e));
  }
  return out;
}

void LandmarkSlam::finish() {
  backend_->finish();
  refreshAll();
}

const std::vector<Pose>& LandmarkSlam::smooth() {
  smoothed_.clear();
  if (!params_.smooth) return smoothed_;
  std::vector<Eigen::Vector3d> landmarks;
  std::vector<LandmarkClass> classes;
  for (std::size_t k = 0; k < map_.size(); ++k) {
    landmarks.push_back(backend_->landmark(static_cast<int>(k)));
    classes.push_back(map_[k].cls);
  }
  smoothed_ = smoother_.solve(backend_->trajectory(), landmarks, classes);
  return smoothed_;
}

}  // namespace slam
}  // namespace scanfeat
