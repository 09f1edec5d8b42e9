// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/association.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <flann/flann.hpp>

namespace scanfeat {
namespace slam {

bool strategyFromName(const std::string& name, AssociationStrategy& out) {
  if (name == "nn") return out = AssociationStrategy::nearest_neighbour, true;
  if (name == "jcbb") return out = AssociationStrategy::jcbb, true;
  return false;
}

const char* toString(AssociationStrategy s) {
  return s == AssociationStrategy::jcbb ? "jcbb" : "nn";
}

Status AssociationParams::validate() const {
  auto bad = [](const char* what) { return Status::error(StatusCode::invalid_parameter, what); };
  if (!(gate_probability > 0.5 && gate_probability < 1.0))
    return bad("association gate probability must be in (0.5, 1)");
  if (!(search_radius > 0.0 && search_radius < 1e3))
    return bad("association search radius must be in (0, 1000) m");
  if (!(line_sample_spacing >= 0.05 && line_sample_spacing < 1e3))
    return bad("association line sample spacing must be in [0.05, 1000) m");
  if (!(line_overlap_margin >= 0.0 && line_overlap_margin < 1e3))
    return bad("association line overlap margin must be in [0, 1000) m");
  if (!(max_direction_difference > 0.0 && max_direction_difference <= kPi))
    return bad("association direction difference must be in (0, 180] deg");
  if (jcbb_max_nodes < 1) return bad("JCBB node budget must be >= 1");
  return Status::success();
}

int AssociationResult::pairings() const {
  return static_cast<int>(std::count_if(match.begin(), match.end(), [](int m) { return m >= 0; }));
}

// ---------------------------------------------------------------------------------------------
// The k-d tree. FLANN's single-tree index rebuilds itself on every addPoints, and a map grows
// or extends a few landmarks per scan: new points wait in a short list searched one by one, and
// the tree is rebuilt over all points when that list is full. The search is exact either way
// (FLANN's test, squared float distance below the radius), so the candidates are the same.

struct LandmarkIndex::Impl {
  using Tree = flann::Index<flann::L2_Simple<float>>;
  static constexpr std::size_t kPending = 256;  // points outside the tree before a rebuild
  double spacing;
  std::unique_ptr<Tree> tree;
  std::vector<float> xy;         // every point, x and y
  std::vector<float> tree_data;  // the points the tree was built over (FLANN points into it)
  std::size_t built = 0;         // points in the tree: the first `built` of xy
  std::vector<int> owner;        // point -> landmark id
  struct Indexed {
    bool any = false;
    Eigen::Vector2d a0, a1;  // the part of the landmark already in the index
  };
  std::vector<Indexed> indexed;

  void add(int id, const std::vector<Eigen::Vector2d>& pts) {
    for (const Eigen::Vector2d& p : pts) {
      xy.push_back(static_cast<float>(p.x()));
      xy.push_back(static_cast<float>(p.y()));
    }
    owner.insert(owner.end(), pts.size(), id);
    if (owner.size() - built > kPending) build();
  }

  void build() {
    tree_data = xy;
    built = owner.size();
    flann::Matrix<float> m(tree_data.data(), built, 2);
    tree.reset(new Tree(m, flann::KDTreeSingleIndexParams(8)));
    tree->buildIndex();
  }
};

LandmarkIndex::LandmarkIndex(double spacing) : impl_(new Impl) { impl_->spacing = spacing; }
LandmarkIndex::~LandmarkIndex() = default;
LandmarkIndex::LandmarkIndex(LandmarkIndex&&) noexcept = default;
LandmarkIndex& LandmarkIndex::operator=(LandmarkIndex&&) noexcept = default;

std::size_t LandmarkIndex::points() const { return impl_->owner.size(); }

namespace {

// Points from a to b (inclusive) no further apart than `spacing`.
void samples(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double spacing,
             std::vector<Eigen::Vector2d>& out) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
  for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
}

}  // namespace

void LandmarkIndex::update(int id, const MapLandmark& l) {
  Impl& im = *impl_;
  if (static_cast<int>(im.indexed.size()) <= id) im.indexed.resize(id + 1);
  Impl::Indexed& ix = im.indexed[id];
  std::vector<Eigen::Vector2d> pts;
  if (l.cls != LandmarkClass::line) {
    if (!ix.any) pts.push_back(l.mean.head<2>());
    ix.a0 = ix.a1 = l.mean.head<2>();
  } else if (!ix.any) {
    samples(l.e0, l.e1, im.spacing, pts);
    ix.a0 = l.e0, ix.a1 = l.e1;
  } else {
    // Only the part of the extent beyond what is indexed.
    const Eigen::Vector2d u =
        (ix.a1 - ix.a0).norm() > 1e-9 ? (ix.a1 - ix.a0).normalized() : Eigen::Vector2d(1, 0);
    const double t0 = u.dot(l.e0 - ix.a0), t1 = u.dot(l.e1 - ix.a0), len = (ix.a1 - ix.a0).norm();
    const double lo = std::min(t0, t1), hi = std::max(t0, t1);
    const Eigen::Vector2d lo_pt = t0 < t1 ? l.e0 : l.e1, hi_pt = t0 < t1 ? l.e1 : l.e0;
    if (lo < -0.5 * im.spacing) {
      samples(lo_pt, ix.a0, im.spacing, pts);
      ix.a0 = lo_pt;
    }
    if (hi > len + 0.5 * im.spacing) {
      samples(ix.a1, hi_pt, im.spacing, pts);
      ix.a1 = hi_pt;
    }
  }
  ix.any = true;
  im.add(id, pts);
}

void LandmarkIndex::rebuild(const std::vector<MapLandmark>& map) {
  const double spacing = impl_->spacing;
  impl_.reset(new Impl);
  impl_->spacing = spacing;
  for (std::size_t k = 0; k < map.size(); ++k)
    if (!map[k].merged) update(static_cast<int>(k), map[k]);
  if (impl_->owner.size() > impl_->built) impl_->build();
}

void LandmarkIndex::query(const std::vector<Eigen::Vector2d>& points, double radius,
                          std::vector<int>& ids) const {
  ids.clear();
  const Impl& im = *impl_;
  if (im.owner.empty() || points.empty()) return;
  std::vector<float> q(2 * points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    q[2 * k] = static_cast<float>(points[k].x());
    q[2 * k + 1] = static_cast<float>(points[k].y());
  }
  const float r2 = static_cast<float>(radius * radius);
  if (im.tree) {
    flann::Matrix<float> qm(q.data(), points.size(), 2);
    std::vector<std::vector<std::size_t>> idx;
    std::vector<std::vector<float>> dist;
    flann::SearchParams sp(flann::FLANN_CHECKS_UNLIMITED);
    im.tree->radiusSearch(qm, idx, dist, r2, sp);
    for (const auto& row : idx)
      for (std::size_t p : row) ids.push_back(im.owner[p]);
  }
  for (std::size_t p = im.built; p < im.owner.size(); ++p)
    for (std::size_t k = 0; k < points.size(); ++k) {
      const float dx = q[2 * k] - im.xy[2 * p], dy = q[2 * k + 1] - im.xy[2 * p + 1];
      if (dx * dx + dy * dy < r2) {
        ids.push_back(im.owner[p]);
        break;
      }
    }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

void observationSearchPoints(const Observation& o, const Pose& pose, double spacing,
                             std::vector<Eigen::Vector2d>& out) {
  out.clear();
  if (o.cls == LandmarkClass::line)
    samples(toParent(pose, o.p0), toParent(pose, o.p1), spacing, out);
  else
    out.push_back(toParent(pose, o.z.head<2>()));
}

void landmarkSearchPoints(const MapLandmark& l, double spacing, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  if (l.cls == LandmarkClass::line)
    samples(l.e0, l.e1, spacing, out);
  else
    out.push_back(l.mean.head<2>());
}

// ---------------------------------------------------------------------------------------------
// Compatibility.

bool shapeCompatible(const Observation& o, const Pose& pose, const MapLandmark& l,
                     const AssociationParams& p) {
  if (o.cls != l.cls) return false;
  if (o.cls == LandmarkClass::line) {
    return segmentGap(l.mean.x(), toParent(pose, o.p0), toParent(pose, o.p1), l.e0, l.e1) <=
           p.line_overlap_margin;
  }
  if (o.cls == LandmarkClass::circle) return true;
  return std::abs(wrapAngle(o.direction + pose.z() - l.direction)) <= p.max_direction_difference;
}

namespace {

// Squared Mahalanobis distance of innovation v with covariance S (infinite if S is not PD).
double mahalanobis(const Eigen::VectorXd& v, const Eigen::MatrixXd& S) {
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return v.dot(llt.solve(v));
}

}  // namespace

double individualDistance(const Observation& o, const Pose& pose, const MapLandmark& l,
                          const Eigen::MatrixXd& C) {
  const int dim = o.dim();
  Eigen::Vector3d h;
  Eigen::Matrix3d hx, hl;
  predictObservation(o.cls, pose, l.mean, h, &hx, &hl);
  Eigen::MatrixXd H(dim, 3 + dim);
  H.leftCols(3) = hx.topRows(dim);
  H.rightCols(dim) = hl.topLeftCorner(dim, dim);
  const Eigen::MatrixXd S = H * C * H.transpose() + o.R.topLeftCorner(dim, dim);
  return mahalanobis(innovation(o.cls, o.z, h).head(dim), S);
}

double jointDistance(const std::vector<Observation>& obs, const std::vector<int>& obs_index,
                     const std::vector<int>& ids, const Pose& pose,
                     const std::vector<MapLandmark>& map, const std::vector<int>& order,
                     const Eigen::MatrixXd& C) {
  if (obs_index.empty()) return 0.0;
  std::map<int, int> offset;
  int cols = 3;
  for (int id : order) {
    offset[id] = cols;
    cols += dimension(map[id].cls);
  }
  int rows = 0;
  for (int i : obs_index) rows += obs[i].dim();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(rows, cols), R = Eigen::MatrixXd::Zero(rows, rows);
  Eigen::VectorXd v(rows);
  int r = 0;
  for (std::size_t k = 0; k < obs_index.size(); ++k) {
    const Observation& o = obs[obs_index[k]];
    const int dim = o.dim(), off = offset.at(ids[k]);
    Eigen::Vector3d h;
    Eigen::Matrix3d hx, hl;
    predictObservation(o.cls, pose, map[ids[k]].mean, h, &hx, &hl);
    H.block(r, 0, dim, 3) = hx.topRows(dim);
    H.block(r, off, dim, dim) = hl.topLeftCorner(dim, dim);
    R.block(r, r, dim, dim) = o.R.topLeftCorner(dim, dim);
    v.segment(r, dim) = innovation(o.cls, o.z, h).head(dim);
    r += dim;
  }
  return mahalanobis(v, H * C * H.transpose() + R);
}

namespace {

struct Pair {
  int obs, id;
  double d2;
};

// Joint Compatibility Branch and Bound over the individually compatible pairs: the hypothesis
// with the most pairings whose joint distance passes the gate; among equals, the smallest
// joint distance.
class Jcbb {
 public:
  Jcbb(const std::vector<Observation>& obs, const Pose& pose, const std::vector<MapLandmark>& map,
       const std::vector<int>& order, const Eigen::MatrixXd& C,
       const std::vector<std::vector<Pair>>& candidates, double gate_p, long max_nodes)
      : obs_(obs),
        pose_(pose),
        map_(map),
        order_(order),
        C_(C),
        cand_(candidates),
        gate_p_(gate_p),
        max_nodes_(max_nodes) {}

  void run(std::vector<int>& match, double& d2, long& nodes) {
    best_obs_.clear(), best_ids_.clear();
    best_d2_ = 0.0;
    recurse(0, 0.0, 0);
    match.assign(obs_.size(), -1);
    for (std::size_t k = 0; k < best_obs_.size(); ++k) match[best_obs_[k]] = best_ids_[k];
    d2 = best_d2_;
    nodes = nodes_;
  }

 private:
  void recurse(std::size_t level, double d2, int dims) {
    if (++nodes_ > max_nodes_) return;
    const std::size_t have = cur_obs_.size(), best = best_obs_.size();
    if (level == obs_.size()) {
      if (have > best || (have == best && d2 < best_d2_)) {
        best_obs_ = cur_obs_, best_ids_ = cur_ids_;
        best_d2_ = d2;
      }
      return;
    }
    // Bound: the rest cannot beat the best (a pairing never lowers the joint distance).
    std::size_t possible = have;
    for (std::size_t l = level; l < obs_.size(); ++l) possible += !cand_[l].empty();
    if (possible < best || (possible == best && d2 >= best_d2_ && best > 0)) return;
    for (const Pair& p : cand_[level]) {
      if (std::find(cur_ids_.begin(), cur_ids_.end(), p.id) != cur_ids_.end()) continue;
      cur_obs_.push_back(p.obs), cur_ids_.push_back(p.id);
      const int nd = dims + obs_[p.obs].dim();
      const double jd = jointDistance(obs_, cur_obs_, cur_ids_, pose_, map_, order_, C_);
      if (jd < gateThreshold(nd, gate_p_)) recurse(level + 1, jd, nd);
      cur_obs_.pop_back(), cur_ids_.pop_back();
      if (nodes_ > max_nodes_) return;
    }
    recurse(level + 1, d2, dims);  // the observation left unpaired
  }

  const std::vector<Observation>& obs_;
  const Pose& pose_;
  const std::vector<MapLandmark>& map_;
  const std::vector<int>& order_;
  const Eigen::MatrixXd& C_;
  const std::vector<std::vector<Pair>>& cand_;
  double gate_p_;
  long max_nodes_, nodes_ = 0;
  std::vector<int> cur_obs_, cur_ids_, best_obs_, best_ids_;
  double best_d2_ = 0.0;
};

}  // namespace

void associate(const std::vector<Observation>& obs, const Pose& pose,
               const Eigen::Matrix3d& pose_cov, const std::vector<MapLandmark>& map,
               const LandmarkIndex& index, const JointCovariance& cov, const AssociationParams& p,
               AssociationResult& out) {
  out = AssociationResult();
  out.match.assign(obs.size(), -1);
  if (obs.empty() || map.empty()) return;
  // The search reaches as far as the pose's position is uncertain (3 sigma), and then some.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(pose_cov.topLeftCorner<2, 2>());
  const double pos_sigma = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
  const double radius = p.search_radius + 3.0 * (std::isfinite(pos_sigma) ? pos_sigma : 0.0);
  std::vector<std::vector<int>> found(obs.size());
  std::vector<Eigen::Vector2d> pts;
  std::vector<int> order;
  // A line may continue a map line across a gap of up to line_overlap_margin.
  const double line_radius =
      std::max(p.search_radius, p.line_overlap_margin) + (radius - p.search_radius);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    observationSearchPoints(obs[i], pose, p.line_sample_spacing, pts);
    std::vector<int> ids;
    index.query(pts, obs[i].cls == LandmarkClass::line ? line_radius : radius, ids);
    for (int id : ids)
      if (id < static_cast<int>(map.size()) && !map[id].merged &&
          shapeCompatible(obs[i], pose, map[id], p))
        found[i].push_back(id);
    order.insert(order.end(), found[i].begin(), found[i].end());
  }
  std::sort(order.begin(), order.end());
  order.erase(std::unique(order.begin(), order.end()), order.end());
  if (order.empty()) return;
  const Eigen::MatrixXd C = cov(order);
  std::map<int, int> offset;
  int off = 3;
  for (int id : order) offset[id] = off, off += dimension(map[id].cls);
  // Individual compatibility.
  std::vector<std::vector<Pair>> cand(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const int dim = obs[i].dim();
    const double gate = gateThreshold(dim, p.gate_probability);
    for (int id : found[i]) {
      const int o = offset[id];
      Eigen::MatrixXd Ci(3 + dim, 3 + dim);
      Ci.topLeftCorner(3, 3) = C.topLeftCorner(3, 3);
      Ci.topRightCorner(3, dim) = C.block(0, o, 3, dim);
      Ci.bottomLeftCorner(dim, 3) = C.block(o, 0, dim, 3);
      Ci.bottomRightCorner(dim, dim) = C.block(o, o, dim, dim);
      ++out.candidates;
      const double d2 = individualDistance(obs[i], pose, map[id], Ci);
      if (d2 < gate) cand[i].push_back({static_cast<int>(i), id, d2});
    }
    std::sort(cand[i].begin(), cand[i].end(),
              [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });
  }
  if (p.strategy == AssociationStrategy::jcbb) {
    Jcbb(obs, pose, map, order, C, cand, p.gate_probability, p.jcbb_max_nodes)
        .run(out.match, out.joint_d2, out.nodes);
    return;
  }
  // Nearest neighbour: the closest pairs first, each observation and landmark used once.
  std::vector<Pair> all;
  for (const auto& c : cand) all.insert(all.end(), c.begin(), c.end());
  std::sort(all.begin(), all.end(), [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });
  std::vector<int> used;
  std::vector<int> oi, li;
  for (const Pair& q : all) {
    if (out.match[q.obs] >= 0 || std::find(used.begin(), used.end(), q.id) != used.end()) continue;
    out.match[q.obs] = q.id;
    used.push_back(q.id);
    oi.push_back(q.obs), li.push_back(q.id);
  }
  out.joint_d2 = jointDistance(obs, oi, li, pose, map, order, C);
}

}  // namespace slam
}  // namespace scanfeat
