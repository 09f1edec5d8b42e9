// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/features/adaptive_curvature.h"

#include <algorithm>
#include <cmath>

#include "scanfeat/features/curvature_segmentation.h"

namespace scanfeat {

Status CurvatureParams::validate() const {
  if (k_min < 1)
    return Status::error(StatusCode::invalid_parameter, "curvature.k_min must be >= 1");
  if (k_max < k_min)
    return Status::error(StatusCode::invalid_parameter,
                         "curvature.k_max must be >= curvature.k_min");
  if (k_max > 200)
    return Status::error(StatusCode::invalid_parameter, "curvature.k_max must be <= 200");
  if (!(u_k >= 0.0) || !std::isfinite(u_k))
    return Status::error(StatusCode::invalid_parameter,
                         "curvature.u_k must be a finite value >= 0 (m)");
  if (!(smoothing_sigma >= 0.0) || smoothing_sigma > 10.0)
    return Status::error(StatusCode::invalid_parameter,
                         "curvature.smoothing_sigma must lie in [0, 10] readings");
  return Status::success();
}

Status CurvatureSegmentationParams::validate() const {
  if (!(corner_threshold > 0.0 && corner_threshold < 1.0))
    return Status::error(StatusCode::invalid_parameter,
                         "segmentation.corner_threshold must lie in (0, 1)");
  if (nms_radius < 0)
    return Status::error(StatusCode::invalid_parameter, "segmentation.nms_radius must be >= 0");
  if (!(curve_mean_min >= 0.0) || !(curve_ss_max >= 0.0) || !(curve_ratio_min >= 0.0))
    return Status::error(StatusCode::invalid_parameter,
                         "segmentation.curve_* thresholds must be >= 0");
  return Status::success();
}

void computeAdaptiveCurvature(const Scan& scan, const std::vector<Cluster>& clusters,
                              const CurvatureParams& params, CurvatureProfile& out) {
  const int m = static_cast<int>(scan.readings());
  out.kf.assign(m, 0);
  out.kb.assign(m, 0);
  out.kappa.assign(m, 0.0);
  out.arc.resize(m);
  const double* x = scan.x.data();
  const double* y = scan.y.data();
  double* arc = out.arc.data();
  if (m > 0) arc[0] = 0.0;
  for (int k = 1; k < m; ++k) {
    const double dx = x[k] - x[k - 1], dy = y[k] - y[k - 1];
    arc[k] = arc[k - 1] + std::sqrt(dx * dx + dy * dy);
  }
  const double uk = params.u_k;
  // Excess of path length over chord between readings a < b; the window grows while it stays
  // below U_k. It never decreases when a window grows and a sub-path's excess is never larger
  // (triangle inequality), so the window ends i + kf[i] and starts i - kb[i] never move
  // backwards: two pointers give the exact windows of the definition in O(1) per reading.
  auto exceeds = [&](int a, int b) {
    const double excess = arc[b] - arc[a] - uk;
    if (!(excess > 0)) return false;
    const double dx = x[b] - x[a], dy = y[b] - y[a];
    return dx * dx + dy * dy <= excess * excess;  // chord + U_k <= arc
  };
  for (const Cluster& c : clusters) {
    int end = c.first;    // last accepted window end
    int start = c.first;  // first window start not yet known to fail
    for (int i = c.first; i <= c.last; ++i) {
      const int fmin = std::min(params.k_min, c.last - i),
                fmax = std::min(params.k_max, c.last - i);
      end = std::max(end, i + fmin);
      while (end + 1 <= i + fmax && !exceeds(i, end + 1)) ++end;
      const int kf = std::max(end - i, fmin);
      const int bmin = std::min(params.k_min, i - c.first),
                bmax = std::min(params.k_max, i - c.first);
      start = std::max(start, i - bmax);
      while (start < i - bmin && exceeds(start, i)) ++start;
      const int kb = std::max(i - start, bmin);
      out.kf[i] = kf;
      out.kb[i] = kb;
      if (kf == 0 || kb == 0) continue;
      const double fx = x[i + kf] - x[i], fy = y[i + kf] - y[i];
      const double bx = x[i - kb] - x[i], by = y[i - kb] - y[i];
      const double nn = (fx * fx + fy * fy) * (bx * bx + by * by);
      // Duplicate points give zero-length vectors: curvature 0 (c = -1).
      const double cosang = nn > 0 ? (fx * bx + fy * by) / std::sqrt(nn) : -1.0;
      const double sign = (fx * by - fy * bx) > 0 ? 1.0 : -1.0;
      out.kappa[i] = sign * std::fabs(0.5 + 0.5 * cosang);
    }
  }
  if (params.smoothing_sigma > 0.0) {
    // Gaussian smoothing inside each cluster, renormalised at the ends.
    const double sg = params.smoothing_sigma;
    const int rad = static_cast<int>(std::ceil(3 * sg));
    out.tmp.assign(out.kappa.begin(), out.kappa.end());
    for (const Cluster& c : clusters)
      for (int i = c.first; i <= c.last; ++i) {
        double s = 0, w = 0;
        for (int j = std::max(c.first, i - rad); j <= std::min(c.last, i + rad); ++j) {
          const double wj = std::exp(-0.5 * (j - i) * (j - i) / (sg * sg));
          s += wj * out.tmp[j];
          w += wj;
        }
        out.kappa[i] = s / w;
      }
  }
}

void findCurvatureCorners(const CurvatureProfile& profile, const Cluster& cluster, int k_min,
                          const CurvatureSegmentationParams& params, std::vector<int>& corners) {
  corners.clear();
  const double* kap = profile.kappa.data();
  const int lo = cluster.first + k_min, hi = cluster.last - k_min;
  for (int i = lo; i <= hi; ++i) {
    const double a = std::fabs(kap[i]);
    if (a <= params.corner_threshold) continue;
    // Local maximum (>= on the left, > on the right keeps one reading of a plateau).
    if (i > cluster.first && a < std::fabs(kap[i - 1])) continue;
    if (i < cluster.last && a <= std::fabs(kap[i + 1])) continue;
    corners.push_back(i);
  }
  // Non-maximum suppression: keep the largest peak within +-radius. Resolving the leftmost
  // pair closer than the radius first (the smaller peak goes; the right one on a tie), as a
  // stack in one pass: the kept prefix has no close pair, so only its last peak can clash
  // with the next one.
  const int radius = params.nms_radius > 0 ? params.nms_radius : k_min;
  std::size_t kept = 0;
  for (std::size_t j = 0; j < corners.size(); ++j) {
    const int c = corners[j];
    bool keep = true;
    while (kept > 0 && c - corners[kept - 1] <= radius) {
      if (std::fabs(kap[corners[kept - 1]]) < std::fabs(kap[c])) {
        --kept;  // the kept peak is the smaller: it goes, and c meets the one before it
      } else {
        keep = false;
        break;
      }
    }
    if (keep) corners[kept++] = c;
  }
  corners.resize(kept);
}

bool isCurvePiece(const CurvatureProfile& profile, int first, int last,
                  const CurvatureSegmentationParams& params) {
  if (last <= first) return false;
  double sum = 0, mx = 0;
  for (int i = first; i <= last; ++i) {
    sum += profile.kappa[i];
    mx = std::max(mx, std::fabs(profile.kappa[i]));
  }
  const double mean = sum / (last - first + 1);
  double ss = 0;
  for (int i = first; i <= last; ++i) ss += (profile.kappa[i] - mean) * (profile.kappa[i] - mean);
  return std::fabs(mean) > params.curve_mean_min && ss < params.curve_ss_max && mx > 0 &&
         std::fabs(mean) / mx > params.curve_ratio_min;
}

}  // namespace scanfeat
