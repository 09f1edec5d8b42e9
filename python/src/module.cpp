// SPDX-License-Identifier: BSD-3-Clause
// The Python module scanfeat._scanfeat (pybind11): the library's extraction path, the
// segmenters and fitters by name, the readers and, where built, the off-screen picture. The
// package scanfeat (python/scanfeat/__init__.py) wraps it.
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include "scanfeat/fitting/fit_by_method.h"
#include "scanfeat/io/config.h"
#include "scanfeat/io/json.h"
#include "scanfeat/io/scan_reader.h"
#include "scanfeat/kinds.h"
#include "scanfeat/landmarks/line_quality.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/preprocessing/motion.h"
#include "scanfeat/segmentation/segmenters.h"
#include "scanfeat/slam/icp_odometry.h"
#include "scanfeat/slam/landmark_slam.h"
#include "scanfeat/slam/map_quality.h"
#include "scanfeat/slam/scan_matched_odometry.h"
#ifdef SCANFEAT_PYTHON_RENDER
#include "scanfeat/visualization/landmark_renderer.h"
#include "scanfeat/visualization/scan_view.h"
#endif

namespace py = pybind11;
using namespace scanfeat;
using namespace pybind11::literals;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::object input_error;  // scanfeat.InputError, set at import

[[noreturn]] void throwInput(const std::string& where, const std::string& why) {
  PyErr_SetObject(input_error.ptr(), py::make_tuple(where, why).ptr());
  throw py::error_already_set();
}

// Python values to YAML, emitted by yaml-cpp: typed, never pasted as text.
YAML::Node toYaml(const py::handle& o) {
  if (py::isinstance<py::dict>(o)) {
    YAML::Node n(YAML::NodeType::Map);
    for (auto kv : py::reinterpret_borrow<py::dict>(o)) {
      if (!py::isinstance<py::str>(kv.first))
        throw py::value_error("parameter keys must be strings");
      n[kv.first.cast<std::string>()] = toYaml(kv.second);
    }
    return n;
  }
  if (py::isinstance<py::bool_>(o)) return YAML::Node(o.cast<bool>());
  if (py::isinstance<py::int_>(o)) return YAML::Node(o.cast<long long>());
  if (py::isinstance<py::float_>(o)) {
    const double v = o.cast<double>();
    if (!std::isfinite(v)) throw py::value_error("parameter values must be finite numbers");
    return YAML::Node(v);
  }
  if (py::isinstance<py::str>(o)) return YAML::Node(o.cast<std::string>());
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (auto v : o) n.push_back(toYaml(v));
    return n;
  }
  throw py::value_error("unsupported parameter value of type " +
                        std::string(py::str(o.get_type().attr("__name__"))));
}

// YAML (as paramsToYaml writes it) back to Python values.
py::object fromYaml(const YAML::Node& n) {
  if (n.IsMap()) {
    py::dict d;
    for (const auto& kv : n) d[py::str(kv.first.as<std::string>())] = fromYaml(kv.second);
    return d;
  }
  if (n.IsSequence()) {
    py::list l;
    for (const auto& v : n) l.append(fromYaml(v));
    return l;
  }
  const std::string s = n.as<std::string>();
  if (s == "true") return py::bool_(true);
  if (s == "false") return py::bool_(false);
  long long i;
  double v;
  if (YAML::convert<long long>::decode(n, i) && s.find_first_of(".eE") == std::string::npos)
    return py::int_(i);
  if (YAML::convert<double>::decode(n, v)) return py::float_(v);
  return py::str(s);
}

LandmarkParams paramsFrom(const py::dict& d) {
  LandmarkParams p;
  YAML::Emitter e;
  e << toYaml(d);
  const Status s = io::parseParamsYaml(e.c_str(), p);
  if (!s.ok()) throw py::value_error(s.message);
  return p;
}

// Landmarks as numpy arrays per type: one column per field.
template <typename T, typename V, typename F>
py::array_t<T> column(const std::vector<V>& v, F field) {
  py::array_t<T> a(v.size());
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) m(i) = static_cast<T>(field(v[i]));
  return a;
}
// (n, 2) from a field giving two values.
template <typename T, typename V, typename F>
py::array_t<T> pairs(const std::vector<V>& v, F field) {
  py::array_t<T> a({v.size(), std::size_t{2}});
  auto m = a.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto [x, y] = field(v[i]);
    m(i, 0) = static_cast<T>(x), m(i, 1) = static_cast<T>(y);
  }
  return a;
}
// (n, D, D) covariances.
template <typename V>
py::array_t<double> covariances(const std::vector<V>& v) {
  const auto D = static_cast<std::size_t>(decltype(V::cov)::RowsAtCompileTime);
  py::array_t<double> a({v.size(), D, D});
  auto m = a.template mutable_unchecked<3>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t r = 0; r < D; ++r)
      for (std::size_t c = 0; c < D; ++c) m(i, r, c) = v[i].cov(r, c);
  return a;
}
// The fields every curve and line has: readings and fit quality.
template <typename V>
void rangeFields(const std::vector<V>& v, py::dict& d) {
  d["first"] = column<int>(v, [](const V& x) { return x.first; });
  d["last"] = column<int>(v, [](const V& x) { return x.last; });
  d["n"] = column<int>(v, [](const V& x) { return x.n; });
  d["rms"] = column<double>(v, [](const V& x) { return x.rms; });
  d["cov"] = covariances(v);
}

py::dict landmarkArrays(const Landmarks& lm) {
  using L = LineSegment;
  using C = CircleSegment;
  using E = EllipseSegment;
  py::dict lines, circles, ellipses, corners, edges;
  lines["theta"] = column<double>(lm.lines, [](const L& x) { return x.theta; });
  lines["d"] = column<double>(lm.lines, [](const L& x) { return x.d; });
  lines["p0"] = pairs<double>(lm.lines, [](const L& x) { return std::pair(x.p0.x(), x.p0.y()); });
  lines["p1"] = pairs<double>(lm.lines, [](const L& x) { return std::pair(x.p1.x(), x.p1.y()); });
  rangeFields(lm.lines, lines);
  // The quality figure (line_quality.h) beside the line's own n and rms.
  std::vector<LineQuality> q;
  for (const auto& l : lm.lines) q.push_back(lineQuality(l));
  using Q = LineQuality;
  lines["extent"] = column<double>(q, [](const Q& x) { return x.extent; });
  lines["sigma_theta"] = column<double>(q, [](const Q& x) { return x.sigma_theta; });
  lines["sigma_offset"] = column<double>(q, [](const Q& x) { return x.sigma_offset; });
  lines["range"] = column<double>(q, [](const Q& x) { return x.range; });
  lines["incidence"] = column<double>(q, [](const Q& x) { return x.incidence; });
  lines["stability"] = column<double>(q, [](const Q& x) { return x.stability; });
  circles["xc"] = column<double>(lm.circles, [](const C& x) { return x.xc; });
  circles["yc"] = column<double>(lm.circles, [](const C& x) { return x.yc; });
  circles["rho"] = column<double>(lm.circles, [](const C& x) { return x.rho; });
  rangeFields(lm.circles, circles);
  ellipses["xc"] = column<double>(lm.ellipses, [](const E& x) { return x.xc; });
  ellipses["yc"] = column<double>(lm.ellipses, [](const E& x) { return x.yc; });
  ellipses["a"] = column<double>(lm.ellipses, [](const E& x) { return x.a; });
  ellipses["b"] = column<double>(lm.ellipses, [](const E& x) { return x.b; });
  ellipses["phi"] = column<double>(lm.ellipses, [](const E& x) { return x.phi; });
  rangeFields(lm.ellipses, ellipses);
  corners["x"] = column<double>(lm.corners, [](const Corner& x) { return x.x; });
  corners["y"] = column<double>(lm.corners, [](const Corner& x) { return x.y; });
  corners["alpha"] = column<double>(lm.corners, [](const Corner& x) { return x.alpha; });
  corners["cov"] = covariances(lm.corners);
  corners["lines"] =
      pairs<int>(lm.corners, [](const Corner& x) { return std::pair(x.line_a, x.line_b); });
  py::list type;
  for (const Corner& c : lm.corners) type.append(c.type == CornerType::real ? "real" : "virtual");
  corners["type"] = py::array(type).attr("astype")("U7");
  edges["x"] = column<double>(lm.edges, [](const Edge& x) { return x.x; });
  edges["y"] = column<double>(lm.edges, [](const Edge& x) { return x.y; });
  edges["alpha"] = column<double>(lm.edges, [](const Edge& x) { return x.alpha; });
  edges["cov"] = covariances(lm.edges);
  edges["index"] = column<int>(lm.edges, [](const Edge& x) { return x.index; });
  edges["line"] = column<int>(lm.edges, [](const Edge& x) { return x.line; });
  return py::dict("lines"_a = lines, "circles"_a = circles, "ellipses"_a = ellipses,
                  "corners"_a = corners, "edges"_a = edges);
}

// One extraction: the landmarks, the scan's beam count and time, for arrays and to_dict.
struct Result {
  Landmarks landmarks;
  int beams = 0;
  double time_us = 0.0;
  std::string json(const std::string& source, int index, std::optional<double> stamp,
                   std::optional<std::array<double, 3>> pose, const std::string& frame_id,
                   const std::vector<float>& intensities, bool timing, bool line_quality) const {
    io::ScanRecord rec;
    rec.source = source;
    rec.frame_id = frame_id;
    rec.intensities = &intensities;
    rec.scan = index;
    rec.stamp = stamp;
    rec.pose = pose;
    rec.beams = beams;
    rec.time_us = time_us;
    rec.timing = timing;
    rec.line_quality = line_quality;
    std::string out;
    io::appendJsonLine(rec, landmarks, out);
    return out;
  }
};

// A scan as a reader gives it.
struct Record {
  io::ScanInput in;
};

class Extractor {
 public:
  explicit Extractor(const LandmarkParams& p) : params_(p) {
    const Status s = ex_.setParams(p);
    if (!s.ok()) throw py::value_error(s.message);
  }
  Result extract(const Array& ranges, double angle_min, double angle_increment,
                 std::optional<Array> times, std::optional<std::array<double, 3>> twist) {
    if (ranges.ndim() != 1) throw py::value_error("ranges must be a 1-D array");
    const std::size_t n = static_cast<std::size_t>(ranges.shape(0));
    double dt = 0.0;
    if (times) {
      if (times->ndim() != 1 || static_cast<std::size_t>(times->shape(0)) != n)
        throw py::value_error("times must be a 1-D array with one time per beam");
      // Beam times on a regular grid: their least-squares step.
      const double* t = times->data();
      double sb = 0, st = 0, sbb = 0, sbt = 0;
      for (std::size_t i = 0; i < n; ++i)
        sb += i, st += t[i], sbb += double(i) * i, sbt += i * t[i];
      const double den = n * sbb - sb * sb;
      if (n >= 2 && den > 0) dt = (n * sbt - sb * st) / den;
      if (!std::isfinite(dt) || dt < 0)
        throw py::value_error("times must increase with the beam index");
    }
    std::optional<Twist> tw;
    if (twist) tw = Twist{(*twist)[0], (*twist)[1], (*twist)[2]};
    Result r;
    Status s;
    {
      py::gil_scoped_release unlocked;
      s = ex_.extract(ranges.data(), n, angle_min, angle_increment, dt, tw, r.landmarks);
    }
    if (!s.ok()) throw py::value_error(s.message);
    r.beams = static_cast<int>(n);
    r.time_us = ex_.lastTimeUs();
    return r;
  }
  // Many scans of one geometry in one call: the GIL is released once for all of them, so that
  // threads calling this scale with the cores (one call per scan hands the GIL over twice per
  // scan).
  std::vector<Result> extractMany(const std::vector<Array>& scans, double angle_min,
                                  double angle_increment) {
    for (const Array& a : scans)
      if (a.ndim() != 1) throw py::value_error("every scan's ranges must be a 1-D array");
    std::vector<Result> out(scans.size());
    std::vector<Status> st(scans.size());
    {
      py::gil_scoped_release unlocked;
      for (std::size_t k = 0; k < scans.size(); ++k) {
        const auto n = static_cast<std::size_t>(scans[k].shape(0));
        st[k] = ex_.extract(scans[k].data(), n, angle_min, angle_increment, 0.0, std::nullopt,
                            out[k].landmarks);
        out[k].beams = static_cast<int>(n);
        out[k].time_us = ex_.lastTimeUs();
      }
    }
    for (std::size_t k = 0; k < st.size(); ++k)
      if (!st[k].ok()) throw py::value_error("scan " + std::to_string(k) + ": " + st[k].message);
    return out;
  }
  Result extractPoints(const Array& xy) {
    if (xy.ndim() != 2 || xy.shape(1) != 2) throw py::value_error("xy must be an (N, 2) array");
    pcl::PointCloud<pcl::PointXYZ> cloud;
    cloud.resize(static_cast<std::size_t>(xy.shape(0)));
    auto a = xy.unchecked<2>();
    for (std::size_t i = 0; i < cloud.size(); ++i)
      cloud[i].x = static_cast<float>(a(i, 0)), cloud[i].y = static_cast<float>(a(i, 1)),
      cloud[i].z = 0;
    Result r;
    Status s;
    {
      py::gil_scoped_release unlocked;
      s = ex_.extract(cloud, std::nullopt, r.landmarks);
    }
    if (!s.ok()) throw py::value_error(s.message);
    r.beams = static_cast<int>(cloud.size());
    r.time_us = ex_.lastTimeUs();
    return r;
  }
  // As the command: de-skew (when the parameters ask for it) from the record's velocities or
  // from the odometry of the previous record of the same source.
  Result extractRecord(const Record& rec) {
    Result r;
    Status s;
    {
      py::gil_scoped_release unlocked;
      if (rec.in.polar()) {
        const auto twist = motion_.update(rec.in.source, rec.in.record, params_.preprocess);
        s = ex_.extract(rec.in.record, twist, r.landmarks);
      } else {
        s = ex_.extract(*rec.in.cloud, std::nullopt, r.landmarks);
      }
    }
    if (!s.ok()) throwInput(rec.in.position(), s.message);
    r.beams = static_cast<int>(ex_.scan().beams());
    r.time_us = ex_.lastTimeUs();
    return r;
  }
  // The last scan's readings in the sensor frame, (N, 2): what scan-matched SLAM matches.
  py::array_t<double> scanPoints() const {
    const Scan& sc = ex_.scan();
    py::array_t<double> a({sc.readings(), std::size_t{2}});
    for (std::size_t k = 0; k < sc.readings(); ++k)
      a.mutable_at(k, 0) = sc.x[k], a.mutable_at(k, 1) = sc.y[k];
    return a;
  }
  ScanExtractor& raw() { return ex_; }

 private:
  LandmarkParams params_;
  ScanExtractor ex_;
  MotionTracker motion_;
};

template <typename Kind>
Kind kindFrom(const std::string& name, const char* what) {
  Kind k;
  if (!fromString(name, k))
    throw py::value_error(std::string("unknown ") + what + " '" + name + "' (choose from " +
                          kindNames<Kind>() + ")");
  return k;
}

// Points (N, 2) seen from the origin: ranges and bearings for the fitters' noise model.
struct Points {
  std::vector<double> x, y, r, phi;
};
Points pointsOf(const Array& xy) {
  if (xy.ndim() != 2 || xy.shape(1) != 2) throw py::value_error("xy must be an (N, 2) array");
  Points p;
  auto a = xy.unchecked<2>();
  for (py::ssize_t i = 0; i < xy.shape(0); ++i) {
    const double x = a(i, 0), y = a(i, 1);
    if (!std::isfinite(x) || !std::isfinite(y)) throw py::value_error("xy must be finite");
    p.x.push_back(x), p.y.push_back(y);
    p.r.push_back(std::hypot(x, y)), p.phi.push_back(std::atan2(y, x));
  }
  return p;
}

py::array_t<double> matrix(const double* m, int rows, int cols) {
  py::array_t<double> a({rows, cols});
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) a.mutable_at(i, j) = m[i + rows * j];  // Eigen: column-major
  return a;
}

// The scans of a file, read on a thread of their own into a short queue: iterating a large log
// holds a few scans, not the file's. An abandoned iterator stops the reading.
class ScanIterator {
 public:
  ScanIterator(const std::string& path, const std::string& topic, const std::string& format)
      : path_(path) {
    ro_.topic = topic;
    if (!format.empty() && !io::formatFromName(format, ro_.format))
      throw py::value_error("unknown format '" + format +
                            "' (auto, pcd, carmen, bag, csv, mcap, db3)");
    ro_.stop = [this] { return stop_.load(); };
    thread_ = std::thread([this] { run(); });
  }
  ~ScanIterator() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  Record next() {
    io::ScanInput in;
    bool got = false;
    {
      py::gil_scoped_release unlocked;
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [this] { return !queue_.empty() || done_; });
      if (!queue_.empty()) {
        in = std::move(queue_.front());
        queue_.pop_front();
        got = true;
        cv_.notify_all();
      }
    }
    if (!got) {
      if (!why_.empty()) {
        const std::string where = where_, why = why_;
        why_.clear();
        throwInput(where, why);
      }
      throw py::stop_iteration();
    }
    return Record{std::move(in)};
  }

 private:
  struct Stop {};
  void run() {
    Status s;
    try {
      s = io::readScans(
          path_, ro_,
          [this](io::ScanInput& in) {
            std::unique_lock<std::mutex> l(m_);
            cv_.wait(l, [this] { return queue_.size() < kQueue || stop_; });
            if (stop_) throw Stop{};
            queue_.emplace_back();
            io::takeScan(in, queue_.back());
            cv_.notify_all();
          },
          [this](const std::string& where, const std::string& why) {
            std::lock_guard<std::mutex> l(m_);
            where_ = where, why_ = why;
            return false;
          });
    } catch (const Stop&) {
    } catch (const std::exception& e) {
      s = Status::error(StatusCode::io_error, e.what());
    }
    std::lock_guard<std::mutex> l(m_);
    if (!s.ok() && why_.empty() && !stop_) where_ = path_, why_ = s.message;
    done_ = true;
    cv_.notify_all();
  }
  static constexpr std::size_t kQueue = 16;
  std::string path_;
  io::ReadOptions ro_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<io::ScanInput> queue_;
  std::atomic<bool> stop_{false};
  bool done_ = false;
  std::string where_, why_;
};

// Landmark SLAM over a sequence of scans (docs/slam.md): odometry poses as the robot reports
// them, and each scan's landmarks; the first scan fixes the map frame.
class Slam {
 public:
  Slam(const std::string& backend, const std::string& association,
       const std::array<double, 4>& odometry_model, const std::array<double, 3>& model_error,
       const std::vector<std::string>& use, double min_line_stability, const std::string& motion,
       const std::array<double, 4>& scan_match_noise, double scan_match_inliers, bool smooth) {
    slam::SlamParams p;
    p.smooth = smooth;
    if (smooth && backend != "ekf")
      throw py::value_error(
          "smooth is for backend 'ekf' (the graph's trajectory is smoothed already)");
    if (motion != "odometry" && motion != "icp")
      throw py::value_error("motion must be 'odometry' or 'icp', not '" + motion + "'");
    icp_motion_ = motion == "icp";
    match_.noise.xy_floor = scan_match_noise[0], match_.noise.xy_per_m = scan_match_noise[1];
    match_.noise.theta_floor = deg2rad(scan_match_noise[2]);
    match_.noise.theta_per_rad = scan_match_noise[3];
    match_.min_inlier_share = scan_match_inliers;
    if (const Status ms = match_.validate(); !ms.ok()) throw py::value_error(ms.message);
    if (!slam::backendFromName(backend, p.backend))
      throw py::value_error("backend must be 'ekf' or 'graph', not '" + backend + "'");
    if (!slam::strategyFromName(association, p.association.strategy))
      throw py::value_error("association must be 'nn' or 'jcbb', not '" + association + "'");
    p.odometry.a1 = odometry_model[0], p.odometry.a2 = odometry_model[1];
    p.odometry.a3 = odometry_model[2], p.odometry.a4 = odometry_model[3];
    // The command's limits (--model-error): theta up to 90 deg, distances up to 10 m.
    if (!(model_error[0] >= 0 && model_error[0] <= 90) ||
        !(model_error[1] >= 0 && model_error[1] <= 10) ||
        !(model_error[2] >= 0 && model_error[2] <= 10))
      throw py::value_error("model_error wants theta in [0, 90] deg and d, point in [0, 10] m");
    p.observations.model_sigma_theta = deg2rad(model_error[0]);
    p.observations.model_sigma_d = model_error[1];
    p.observations.model_sigma_point = model_error[2];
    p.observations.line_min_stability = min_line_stability;
    Status st = slam::setObservedTypes(use, p.observations);
    if (!st.ok()) throw py::value_error("use: " + st.message);
    st = p.validate();
    if (!st.ok()) throw py::value_error(st.message);
    slam_ = std::make_unique<slam::LandmarkSlam>(p);
  }
  py::dict add(const Result& r, const std::array<double, 3>& odometry,
               std::optional<std::array<double, 3>> start, std::optional<Array> points) {
    const slam::Pose odo(odometry[0], odometry[1], odometry[2]);
    if (!odo.allFinite()) throw py::value_error("odometry must be finite");
    std::vector<Eigen::Vector2d> pts;
    if (icp_motion_) {
      if (!points || points->ndim() != 2 || points->shape(1) != 2)
        throw py::value_error(
            "motion='icp' needs each scan's points, an (N, 2) array "
            "(Extractor.scan_points())");
      auto a = points->unchecked<2>();
      pts.resize(static_cast<std::size_t>(a.shape(0)));
      for (std::size_t k = 0; k < pts.size(); ++k) pts[k] = Eigen::Vector2d(a(k, 0), a(k, 1));
    }
    slam::ScanUpdate up;
    bool scan_matched = false;
    {
      py::gil_scoped_release unlocked;
      if (!slam_->started()) {
        const slam::Pose s0 = start ? slam::Pose((*start)[0], (*start)[1], (*start)[2]) : odo;
        slam_->start(s0);
        slam_->addScan(slam::OdometryStep(), r.landmarks, up);
        if (icp_motion_) icp_.start(pts, s0);
      } else if (icp_motion_) {
        // As `scanfeat slam --motion icp`.
        const slam::Pose delta = slam::between(last_, odo);
        icp_.next(pts, delta);
        const slam::MotionEstimate e =
            slam::scanMatchedStep(delta, slam_->params().odometry, slam::lastMatch(icp_), match_);
        scan_matched = e.scan_matched;
        slam_->addScan(e.delta, e.cov, r.landmarks, up);
      } else {
        slam_->addScan(slam::odometryStep(last_, odo), r.landmarks, up);
      }
    }
    last_ = odo;
    py::array_t<double> cov({3, 3});
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov.mutable_at(i, j) = up.cov(i, j);
    return py::dict("pose"_a = std::array<double, 3>{up.pose.x(), up.pose.y(), up.pose.z()},
                    "cov"_a = cov, "matched"_a = up.matched, "new"_a = up.added,
                    "tentative"_a = up.tentative, "scan_matched"_a = scan_matched);
  }
  void finish() {
    py::gil_scoped_release unlocked;
    slam_->finish();
  }
  py::array_t<double> trajectory() const { return poseArray(slam_->trajectory()); }
  py::array_t<double> smoothedTrajectory() {
    if (!slam_->params().smooth)
      throw py::value_error("smoothed_trajectory() needs Slam(smooth=True)");
    std::vector<slam::Pose> t;
    {
      py::gil_scoped_release unlocked;
      t = slam_->smooth();
    }
    return poseArray(t);
  }
  static py::array_t<double> poseArray(const std::vector<slam::Pose>& t) {
    py::array_t<double> a({t.size(), std::size_t{3}});
    for (std::size_t k = 0; k < t.size(); ++k)
      for (int j = 0; j < 3; ++j) a.mutable_at(k, j) = t[k](j);
    return a;
  }
  py::list map() const {
    py::list out;
    for (const auto& e : slam_->map()) {
      const int dim = slam::dimension(e.landmark.cls);
      py::array_t<double> mean(dim), cov({dim, dim});
      for (int i = 0; i < dim; ++i) {
        mean.mutable_at(i) = e.landmark.mean(i);
        for (int j = 0; j < dim; ++j) cov.mutable_at(i, j) = e.cov(i, j);
      }
      py::dict d("type"_a = slam::toString(e.landmark.cls), "params"_a = mean, "cov"_a = cov,
                 "seen"_a = e.landmark.seen);
      if (e.landmark.cls == slam::LandmarkClass::line)
        d["extent"] = std::array<std::array<double, 2>, 2>{
            {{e.landmark.e0.x(), e.landmark.e0.y()}, {e.landmark.e1.x(), e.landmark.e1.y()}}};
      out.append(d);
    }
    return out;
  }
  int duplicates() const {
    return slam::countDuplicates(slam_->map(), slam_->params().association);
  }

 private:
  std::unique_ptr<slam::LandmarkSlam> slam_;
  slam::Pose last_ = slam::Pose::Zero();
  bool icp_motion_ = false;
  slam::IcpOdometry icp_;
  slam::ScanMatchParams match_;
};

}  // namespace

PYBIND11_MODULE(_scanfeat, m) {
  m.doc() = "scanfeat: natural landmarks with covariances from 2D laser scans (C++ core)";
  py::object exc_base = py::module_::import("builtins").attr("Exception");
  input_error = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "scanfeat.InputError", "A file could not be read: args are (where, reason).", exc_base.ptr(),
      nullptr));
  m.attr("InputError") = input_error;

  m.def(
      "_params_from_dict", [](const py::dict& d) { return paramsFrom(d); }, "overrides"_a);
  m.def("_params_from_yaml", [](const std::string& path) {
    LandmarkParams p;
    const Status s = io::loadParamsYaml(path, p);
    if (!s.ok()) throw py::value_error(path + ": " + s.message);
    return p;
  });
  py::class_<LandmarkParams>(m, "_Params")
      .def("to_dict",
           [](const LandmarkParams& p) { return fromYaml(YAML::Load(io::paramsToYaml(p))); })
      .def("to_yaml", [](const LandmarkParams& p) { return io::paramsToYaml(p); });

  py::class_<Result>(m, "_Result")
      .def_readonly("beams", &Result::beams)
      .def_readonly("time_us", &Result::time_us)
      .def("arrays", [](const Result& r) { return landmarkArrays(r.landmarks); })
      .def("json", &Result::json, "source"_a, "index"_a, "stamp"_a, "pose"_a, "frame_id"_a,
           "intensities"_a, "timing"_a, "line_quality"_a);

  py::class_<Record>(m, "_Record")
      .def_property_readonly("source", [](const Record& r) { return io::toValidUtf8(r.in.source); })
      .def_property_readonly("index", [](const Record& r) { return r.in.index; })
      .def_property_readonly("position", [](const Record& r) { return r.in.position(); })
      .def_property_readonly("is_cloud", [](const Record& r) { return !r.in.polar(); })
      .def_property_readonly("ranges",
                             [](const Record& r) -> py::object {
                               if (!r.in.polar()) return py::none();
                               return py::array_t<double>(r.in.record.ranges.size(),
                                                          r.in.record.ranges.data());
                             })
      .def_property_readonly("xy",
                             [](const Record& r) -> py::object {
                               if (r.in.polar()) return py::none();
                               const auto& c = *r.in.cloud;
                               py::array_t<double> a({c.size(), std::size_t{2}});
                               for (std::size_t i = 0; i < c.size(); ++i)
                                 a.mutable_at(i, 0) = c[i].x, a.mutable_at(i, 1) = c[i].y;
                               return a;
                             })
      .def_property_readonly("angle_min", [](const Record& r) { return r.in.record.angle_min; })
      .def_property_readonly("angle_increment",
                             [](const Record& r) { return r.in.record.angle_increment; })
      .def_property_readonly("time_increment",
                             [](const Record& r) { return r.in.record.time_increment; })
      .def_property_readonly("stamp", [](const Record& r) { return r.in.record.stamp; })
      .def_property_readonly("pose", [](const Record& r) { return r.in.record.pose; })
      .def_property_readonly("odometry", [](const Record& r) { return r.in.record.odometry; })
      .def_property_readonly("velocity", [](const Record& r) { return r.in.record.velocity; })
      .def_property_readonly("frame_id", [](const Record& r) { return r.in.record.frame_id; })
      .def_property_readonly("intensities", [](const Record& r) -> py::object {
        const auto& v = r.in.record.intensities;
        if (v.empty()) return py::none();
        return py::array_t<float>(v.size(), v.data());
      });

  py::class_<Extractor>(m, "_Extractor")
      .def(py::init<const LandmarkParams&>())
      .def("extract", &Extractor::extract, "ranges"_a, "angle_min"_a, "angle_increment"_a,
           "times"_a = py::none(), "twist"_a = py::none())
      .def("extract_many", &Extractor::extractMany, "scans"_a, "angle_min"_a, "angle_increment"_a)
      .def("extract_points", &Extractor::extractPoints, "xy"_a)
      .def("extract_record", &Extractor::extractRecord, "record"_a)
      .def("scan_points", &Extractor::scanPoints);

  py::class_<Slam>(m, "_Slam")
      .def(py::init<const std::string&, const std::string&, const std::array<double, 4>&,
                    const std::array<double, 3>&, const std::vector<std::string>&, double,
                    const std::string&, const std::array<double, 4>&, double, bool>(),
           "backend"_a, "association"_a, "odometry_model"_a, "model_error"_a, "use"_a,
           "min_line_stability"_a, "motion"_a, "scan_match_noise"_a, "scan_match_inliers"_a,
           "smooth"_a)
      .def("add", &Slam::add, "landmarks"_a, "odometry"_a, "start"_a = py::none(),
           "points"_a = py::none())
      .def("finish", &Slam::finish)
      .def("trajectory", &Slam::trajectory)
      .def("smoothed_trajectory", &Slam::smoothedTrajectory)
      .def("map", &Slam::map)
      .def("duplicates", &Slam::duplicates);
  m.def(
      "_synthesise_odometry",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& poses,
         const std::array<double, 4>& a, unsigned seed) {
        if (poses.ndim() != 2 || poses.shape(1) != 3)
          throw py::value_error("poses must be an (N, 3) array of x, y, theta");
        slam::OdometryNoise noise;
        noise.a1 = a[0], noise.a2 = a[1], noise.a3 = a[2], noise.a4 = a[3];
        const Status st = noise.validate();
        if (!st.ok()) throw py::value_error(st.message);
        slam::OdometrySynthesizer synth(noise, seed);
        py::array_t<double> out({poses.shape(0), py::ssize_t{3}});
        for (py::ssize_t k = 0; k < poses.shape(0); ++k) {
          const slam::Pose o =
              synth.next(slam::Pose(poses.at(k, 0), poses.at(k, 1), poses.at(k, 2)));
          for (int j = 0; j < 3; ++j) out.mutable_at(k, j) = o(j);
        }
        return out;
      },
      "poses"_a, "noise"_a, "seed"_a);
  // Where the extractor reads an array's data: the array's own buffer for C-contiguous
  // float64 input (no copy), a converted copy otherwise.
  m.def("_buffer_address",
        [](const Array& a) { return reinterpret_cast<std::uintptr_t>(a.data()); });
  py::class_<ScanIterator>(m, "_ScanIterator")
      .def(py::init<const std::string&, const std::string&, const std::string&>(), "path"_a,
           "topic"_a = "", "format"_a = "")
      .def("__iter__", [](ScanIterator& it) -> ScanIterator& { return it; })
      .def("__next__", &ScanIterator::next);

  m.def(
      "_segment",
      [](const Array& ranges, double angle_min, double angle_increment, const std::string& method,
         const LandmarkParams& p) {
        if (ranges.ndim() != 1) throw py::value_error("ranges must be a 1-D array");
        SegmenterParams sp = p.segmenter;
        sp.kind = kindFrom<SegmenterKind>(method, "segmenter");
        Scan scan;
        BreakpointSegmentation seg;
        Status s = scanFromRanges(ranges.data(), static_cast<std::size_t>(ranges.shape(0)),
                                  angle_min, angle_increment, scan);
        if (s.ok()) s = sp.validate(scan.angle_increment);
        if (!s.ok()) throw py::value_error(s.message);
        {
          py::gil_scoped_release unlocked;
          runSegmenter(scan, sp, p.noise, seg);
        }
        py::array_t<int> out({seg.clusters.size(), std::size_t{2}});
        for (std::size_t i = 0; i < seg.clusters.size(); ++i) {
          out.mutable_at(i, 0) = scan.beam[seg.clusters[i].first];
          out.mutable_at(i, 1) = scan.beam[seg.clusters[i].last];
        }
        return out;
      },
      "ranges"_a, "angle_min"_a, "angle_increment"_a, "method"_a, "params"_a);

  m.def(
      "_fit_line",
      [](const Array& xy, const std::string& method, const LandmarkParams& p) {
        const LineFitter k = kindFrom<LineFitter>(method, "line fitter");
        const Points q = pointsOf(xy);
        const LineFit f = fitLineWithCovariance(k, q.x.data(), q.y.data(), q.r.data(), q.phi.data(),
                                                static_cast<int>(q.x.size()), p.noise);
        if (!f.status.ok()) throw py::value_error(f.status.message);
        return py::dict("theta"_a = f.theta, "d"_a = f.d, "cov"_a = matrix(f.cov.data(), 2, 2),
                        "p0"_a = py::make_tuple(f.p0.x(), f.p0.y()),
                        "p1"_a = py::make_tuple(f.p1.x(), f.p1.y()), "rms"_a = f.rms, "n"_a = f.n);
      },
      "xy"_a, "method"_a, "params"_a);
  m.def(
      "_fit_circle",
      [](const Array& xy, const std::string& method, const LandmarkParams& p) {
        const CircleFitter k = kindFrom<CircleFitter>(method, "circle fitter");
        const Points q = pointsOf(xy);
        const CircleFit f =
            fitCircleWithCovariance(k, q.x.data(), q.y.data(), q.r.data(), q.phi.data(),
                                    static_cast<int>(q.x.size()), p.noise, p.circles.fit);
        if (!f.status.ok()) throw py::value_error(f.status.message);
        return py::dict("xc"_a = f.xc, "yc"_a = f.yc, "rho"_a = f.rho,
                        "cov"_a = matrix(f.cov.data(), 3, 3), "rms"_a = f.rms, "n"_a = f.n);
      },
      "xy"_a, "method"_a, "params"_a);
  m.def("_kinds", []() {
    return py::dict("segmenters"_a = kindNames<SegmenterKind>(),
                    "line_fitters"_a = kindNames<LineFitter>(),
                    "circle_fitters"_a = kindNames<CircleFitter>());
  });

#ifdef SCANFEAT_PYTHON_RENDER
  m.attr("_can_render") = true;
  m.def(
      "_render",
      [](const Record& rec, const Result& result, const std::string& path, const std::string& title,
         const LandmarkParams& p) {
        Status s;
        {
          py::gil_scoped_release unlocked;
          // The scan and its clusters as the extraction saw them (same parameters), under the
          // landmarks given.
          ScanExtractor ex(p);
          s = rec.in.polar() ? ex.buildScan(rec.in.record, std::nullopt)
                             : ex.buildScan(*rec.in.cloud, std::nullopt);
          if (s.ok()) {
            BreakpointSegmentation seg;
            runSegmenter(ex.scan(), p.segmenter, p.noise, seg);
            ScanView view;
            makeScanView(ex.scan(), seg, result.landmarks, view);
            view.title = title;
            LandmarkRenderer renderer;
            s = renderer.render(view, path);
          }
        }
        if (!s.ok()) throwInput(path, s.message);
      },
      "record"_a, "landmarks"_a, "path"_a, "title"_a, "params"_a);
#else
  m.attr("_can_render") = false;
#endif
}
