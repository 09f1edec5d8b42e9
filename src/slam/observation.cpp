// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/slam/observation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "scanfeat/landmarks/line_quality.h"

namespace scanfeat {
namespace slam {

Status setObservedTypes(const std::vector<std::string>& names, ObservationOptions& options) {
  ObservationOptions o = options;
  o.lines = o.corners = o.virtual_corners = o.edges = o.circles = false;
  for (const auto& n : names) {
    bool* flag = n == "lines"             ? &o.lines
                 : n == "corners"         ? &o.corners
                 : n == "virtual-corners" ? &o.virtual_corners
                 : n == "edges"           ? &o.edges
                 : n == "circles"         ? &o.circles
                                          : nullptr;
    if (!flag)
      return Status::error(
          StatusCode::invalid_parameter,
          "unknown landmark type '" + n + "' (lines, corners, virtual-corners, edges, circles)");
    *flag = true;
  }
  options = o;
  return Status();
}

const char* toString(LandmarkClass c) {
  switch (c) {
    case LandmarkClass::line: return "line";
    case LandmarkClass::real_corner: return "corner";
    case LandmarkClass::virtual_corner: return "virtual_corner";
    case LandmarkClass::edge: return "edge";
    case LandmarkClass::circle: return "circle";
  }
  return "?";
}

namespace {

// A covariance association can gate with: finite, positive definite, not absurdly large.
template <typename M>
bool usable(const M& cov, double max_variance) {
  if (!cov.allFinite() || cov.diagonal().maxCoeff() > max_variance) return false;
  const Eigen::MatrixXd m = cov;
  Eigen::LLT<Eigen::MatrixXd> llt(m);
  return llt.info() == Eigen::Success;
}

void addPoint(LandmarkClass cls, double x, double y, double alpha, const Eigen::Matrix3d& cov,
              int source, const ObservationOptions& o, std::vector<Observation>& out) {
  const Eigen::Matrix2d r = cov.topLeftCorner<2, 2>();
  if (!std::isfinite(x) || !std::isfinite(y) || !usable(r, o.max_variance)) return;
  Observation ob;
  ob.cls = cls;
  ob.z << x, y, 0.0;
  ob.R.topLeftCorner<2, 2>() = r;
  ob.p0 = ob.p1 = Eigen::Vector2d(x, y);
  ob.direction = alpha;
  ob.source = source;
  out.push_back(ob);
}

// Lines of one scan that are one line (pieces of a wall either side of a door or a post): the
// difference of their (theta, d) passes a chi-square gate with the sum of their covariances.
// They become one observation, the information-weighted mean, spanning both segments, so that
// one wall is one landmark (a second piece would otherwise start a landmark of its own beside
// the one the first piece matched).
void mergeCollinearLines(const ObservationOptions& o, std::vector<Observation>& lines) {
  const double gate = gateThreshold(2, o.merge_gate_probability);
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < lines.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < lines.size() && !merged; ++j) {
        Observation& a = lines[i];
        const Observation& b = lines[j];
        Eigen::Vector2d v = b.z.head<2>() - a.z.head<2>();
        v(0) = wrapAngle(v(0));
        const Eigen::Matrix2d ra = a.R.topLeftCorner<2, 2>(), rb = b.R.topLeftCorner<2, 2>();
        if (v.dot((ra + rb).ldlt().solve(v)) >= gate) continue;
        const Eigen::Matrix2d ia = ra.inverse(), ib = rb.inverse(), r = (ia + ib).inverse();
        Eigen::Vector2d zb = b.z.head<2>();
        zb(0) = a.z(0) + v(0);  // on a's side of the angle wrap
        Eigen::Vector2d z = r * (ia * a.z.head<2>() + ib * zb);
        z(0) = wrapAngle(z(0));
        const Eigen::Vector2d n(std::cos(z(0)), std::sin(z(0))), u(-n.y(), n.x());
        double t[4] = {u.dot(a.p0), u.dot(a.p1), u.dot(b.p0), u.dot(b.p1)};
        const double lo = *std::min_element(t, t + 4), hi = *std::max_element(t, t + 4);
        a.z.head<2>() = z;
        a.R.topLeftCorner<2, 2>() = r;
        a.p0 = z(1) * n + lo * u;
        a.p1 = z(1) * n + hi * u;
        a.direction = z(0);
        lines.erase(lines.begin() + static_cast<long>(j));
        merged = true;
      }
  }
}

}  // namespace

void makeObservations(const Landmarks& lm, const ObservationOptions& o,
                      std::vector<Observation>& out) {
  out.clear();
  if (o.lines)
    for (std::size_t k = 0; k < lm.lines.size(); ++k) {
      const LineSegment& l = lm.lines[k];
      if (l.n < o.line_min_points || l.length() < o.line_min_length) continue;
      if (o.line_min_stability > 0 && lineStability(l) < o.line_min_stability) continue;
      if (!std::isfinite(l.theta) || !std::isfinite(l.d) || !usable(l.cov, o.max_variance))
        continue;
      Observation ob;
      ob.cls = LandmarkClass::line;
      ob.z << l.theta, l.d, 0.0;
      ob.R.topLeftCorner<2, 2>() = l.cov;
      ob.p0 = l.p0, ob.p1 = l.p1;
      ob.direction = l.theta;
      ob.source = static_cast<int>(k);
      out.push_back(ob);
    }
  // A corner is computed from its two lines: where one of them is an observation the corner
  // repeats its information, and counted beside it that would be counted twice.
  std::vector<char> line_used(lm.lines.size(), 0);
  for (const auto& ob : out) line_used[ob.source] = 1;
  if (o.merge_collinear) mergeCollinearLines(o, out);
  auto used = [&](int l) {
    return l >= 0 && l < static_cast<int>(line_used.size()) && line_used[l];
  };
  for (std::size_t k = 0; k < lm.corners.size(); ++k) {
    const Corner& c = lm.corners[k];
    if (used(c.line_a) || used(c.line_b)) continue;
    const bool real = c.type == CornerType::real;
    if (real ? o.corners : o.virtual_corners)
      addPoint(real ? LandmarkClass::real_corner : LandmarkClass::virtual_corner, c.x, c.y, c.alpha,
               c.cov, static_cast<int>(k), o, out);
  }
  if (o.edges)
    for (std::size_t k = 0; k < lm.edges.size(); ++k) {
      const Edge& e = lm.edges[k];
      // The end reading is the last beam on the surface: the surface's true end lies up to one
      // reading spacing further on, a different amount from each viewpoint. As a map point it
      // gets that spacing's uniform second moment (s^2 / 3) along the surface.
      Eigen::Matrix3d cov = e.cov;
      if (e.line >= 0 && e.line < static_cast<int>(lm.lines.size())) {
        const LineSegment& l = lm.lines[e.line];
        const double spacing = l.n > 1 ? l.length() / (l.n - 1) : 0.0;
        const Eigen::Vector2d u(-std::sin(e.alpha), std::cos(e.alpha));
        cov.topLeftCorner<2, 2>() += spacing * spacing / 3.0 * u * u.transpose();
      }
      addPoint(LandmarkClass::edge, e.x, e.y, e.alpha, cov, static_cast<int>(k), o, out);
    }
  if (o.circles)
    for (std::size_t k = 0; k < lm.circles.size(); ++k) {
      const CircleSegment& c = lm.circles[k];
      if (!std::isfinite(c.xc) || !std::isfinite(c.yc) || !std::isfinite(c.rho) ||
          !usable(c.cov, o.max_variance))
        continue;
      Observation ob;
      ob.cls = LandmarkClass::circle;
      ob.z << c.xc, c.yc, c.rho;
      ob.R = c.cov;
      ob.p0 = ob.p1 = Eigen::Vector2d(c.xc, c.yc);
      ob.source = static_cast<int>(k);
      out.push_back(ob);
    }
  for (auto& ob : out) {
    if (ob.cls == LandmarkClass::line) {
      ob.R(0, 0) += o.model_sigma_theta * o.model_sigma_theta;
      ob.R(1, 1) += o.model_sigma_d * o.model_sigma_d;
    } else {
      for (int k = 0; k < ob.dim(); ++k) ob.R(k, k) += o.model_sigma_point * o.model_sigma_point;
    }
  }
}

Eigen::Matrix3d sightingCovariance(const Observation& o, const Pose& pose,
                                   const Eigen::Matrix3d& pose_cov, Eigen::Vector3d* l) {
  const int dim = o.dim();
  Eigen::Vector3d lm;
  Eigen::Matrix3d gx, gz;
  landmarkFromObservation(o.cls, pose, o.z, lm, &gx, &gz);
  if (l) *l = lm;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.topLeftCorner(dim, dim) = gx.topRows(dim) * pose_cov * gx.topRows(dim).transpose() +
                                gz.topLeftCorner(dim, dim) * o.R.topLeftCorner(dim, dim) *
                                    gz.topLeftCorner(dim, dim).transpose();
  return cov;
}

Eigen::Vector3d normaliseLine(const Eigen::Vector3d& l, bool* flipped) {
  Eigen::Vector3d r = l;
  const bool f = l.y() < 0.0;
  if (f) r.x() += kPi, r.y() = -l.y();
  r.x() = wrapAngle(r.x());
  if (flipped) *flipped = f;
  return r;
}

void predictObservation(LandmarkClass cls, const Pose& pose, const Eigen::Vector3d& l,
                        Eigen::Vector3d& h, Eigen::Matrix3d* hx, Eigen::Matrix3d* hl,
                        const Eigen::Vector2d& anchor) {
  h.setZero();
  if (hx) hx->setZero();
  if (hl) hl->setZero();
  if (cls == LandmarkClass::line) {
    const double c = std::cos(l.x()), s = std::sin(l.x());
    const double ax = anchor.x() - pose.x(), ay = anchor.y() - pose.y();
    h.x() = l.x() - pose.z();
    h.y() = l.y() + ax * c + ay * s;
    double sign = 1.0;
    if (h.y() < 0.0) h.x() += kPi, h.y() = -h.y(), sign = -1.0;
    h.x() = wrapAngle(h.x());
    if (hx) *hx << 0, 0, -1, -sign * c, -sign * s, 0, 0, 0, 0;
    if (hl) *hl << 1, 0, 0, sign * (-ax * s + ay * c), sign, 0, 0, 0, 0;
    return;
  }
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double dx = l.x() - pose.x(), dy = l.y() - pose.y();
  h.x() = c * dx + s * dy;
  h.y() = -s * dx + c * dy;
  if (hx) *hx << -c, -s, h.y(), s, -c, -h.x(), 0, 0, 0;
  if (hl) *hl << c, s, 0, -s, c, 0, 0, 0, 0;
  if (cls == LandmarkClass::circle) {
    h.z() = l.z();
    if (hl) (*hl)(2, 2) = 1.0;
  }
}

Eigen::Vector3d innovation(LandmarkClass cls, const Eigen::Vector3d& z, const Eigen::Vector3d& h) {
  Eigen::Vector3d v = z - h;
  if (cls == LandmarkClass::line) v.x() = wrapAngle(v.x());
  if (cls != LandmarkClass::circle) v.z() = 0.0;
  return v;
}

void landmarkFromObservation(LandmarkClass cls, const Pose& pose, const Eigen::Vector3d& z,
                             Eigen::Vector3d& l, Eigen::Matrix3d* gx, Eigen::Matrix3d* gz) {
  l.setZero();
  if (gx) gx->setZero();
  if (gz) gz->setZero();
  if (cls == LandmarkClass::line) {
    const double t = z.x() + pose.z(), c = std::cos(t), s = std::sin(t);
    const double lever = -pose.x() * s + pose.y() * c;
    l.x() = t;
    l.y() = z.y() + pose.x() * c + pose.y() * s;
    double sign = 1.0;
    if (l.y() < 0.0) l.x() += kPi, l.y() = -l.y(), sign = -1.0;
    l.x() = wrapAngle(l.x());
    if (gx) *gx << 0, 0, 1, sign * c, sign * s, sign * lever, 0, 0, 0;
    if (gz) *gz << 1, 0, 0, sign * lever, sign, 0, 0, 0, 0;
    return;
  }
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  l.x() = pose.x() + c * z.x() - s * z.y();
  l.y() = pose.y() + s * z.x() + c * z.y();
  if (gx) *gx << 1, 0, -s * z.x() - c * z.y(), 0, 1, c * z.x() - s * z.y(), 0, 0, 0;
  if (gz) *gz << c, -s, 0, s, c, 0, 0, 0, 0;
  if (cls == LandmarkClass::circle) {
    l.z() = z.z();
    if (gz) (*gz)(2, 2) = 1.0;
  }
}

}  // namespace slam
}  // namespace scanfeat
