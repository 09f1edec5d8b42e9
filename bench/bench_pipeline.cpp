// SPDX-License-Identifier: BSD-3-Clause
// Speed of the landmark pipeline and of its stages (Google Benchmark, Release build).
// Results: bench/RESULTS.md.
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>
#include <pcl/point_types.h>

#include "scanfeat/features/adaptive_curvature.h"
#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/circle_fitters.h"
#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/inscribed_angle.h"
#include "scanfeat/fitting/line_fitters.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/io/scan_reader.h"
#include "scanfeat/landmarks/landmark_extractor.h"
#include "scanfeat/landmarks/landmark_pipeline.h"
#include "scanfeat/landmarks/scan_extractor.h"
#include "scanfeat/math.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"
#include "scanfeat/segmentation/segmenters.h"
#include "scanfeat/simulation/scenes.h"
#include "scanfeat/simulation/simulator.h"

using namespace scanfeat;

namespace {

// The laboratory scan from the first pose at sigma_r = 1 cm, over 180 deg with `beams` beams.
Scan labScan(int beams, int pose = 0) {
  const sim::Scene scene = sim::laboratoryScene();
  sim::SensorModel sensor;
  sensor.beams = beams;
  sim::Simulator s(scene, sensor, 42);
  const sim::SimulatedScan sc = s.scan(scene.trajectory[pose]);
  Scan scan;
  scanFromRanges(sc.ranges, sc.angle_min, sc.angle_increment, scan);
  return scan;
}

void BM_Pipeline(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const Scan scan = labScan(beams);
  LandmarkPipeline p;
  Landmarks lm;
  for (auto _ : state) {
    p.run(scan, lm);
    benchmark::DoNotOptimize(lm.lines.data());
  }
  state.counters["beams"] = beams;
  state.counters["ns_per_beam"] =
      benchmark::Counter(static_cast<double>(beams), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  state.counters["landmarks"] = static_cast<double>(lm.size());
}
BENCHMARK(BM_Pipeline)->Arg(361)->Arg(1081)->Arg(4000)->Unit(benchmark::kMicrosecond);

// A wall 3 m ahead made of shallow arcs (radius 2 m, 1 m chords, 6 cm sag) seen from 20 to
// 160 deg by `beams` beams at sigma_r = 2 mm (the pipeline told 1 cm, its default): many corner
// candidates and long unions of pieces that are nearly, but not quite, circles or ellipses. Once
// super-quadratic with ellipses on.
Scan shallowArcs(int beams) {
  const double R = 2.0, c = std::sqrt(R * R - 0.25);
  auto wall = [&](double x) {
    return 3 + c - std::sqrt(R * R - std::pow(x - std::floor(x + 0.5), 2));
  };
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 0.002);
  const double a0 = deg2rad(20), inc = deg2rad(140) / (beams - 1);
  std::vector<double> ranges(beams);
  for (int i = 0; i < beams; ++i) {
    const double cs = std::cos(a0 + i * inc), sn = std::sin(a0 + i * inc);
    double lo = 0, hi = 40;  // the ray meets the wall where t sin - wall(t cos) changes sign
    for (int it = 0; it < 60; ++it) {
      const double t = 0.5 * (lo + hi);
      (t * sn - wall(t * cs) < 0 ? lo : hi) = t;
    }
    ranges[i] = lo + g(rng);
  }
  Scan scan;
  scanFromRanges(ranges, a0, inc, scan);
  return scan;
}

void BM_ShallowArcs(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const Scan scan = shallowArcs(beams);
  LandmarkParams params;
  params.circles.ellipses = state.range(1) != 0;
  LandmarkPipeline p(params);
  Landmarks lm;
  for (auto _ : state) {
    p.run(scan, lm);
    benchmark::DoNotOptimize(lm.lines.data());
  }
  state.counters["ns_per_beam"] =
      benchmark::Counter(static_cast<double>(beams), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  state.counters["landmarks"] = static_cast<double>(lm.size());
}
BENCHMARK(BM_ShallowArcs)
    ->ArgsProduct({{20000, 80000, 320000}, {0, 1}})
    ->ArgNames({"beams", "ellipses"})
    ->Unit(benchmark::kMillisecond);

// All 50 poses of the laboratory trajectory in turn (a mix of scenes, not one lucky scan).
void BM_PipelineTrajectory(benchmark::State& state) {
  std::vector<Scan> scans;
  for (int k = 0; k < 50; ++k) scans.push_back(labScan(361, k));
  LandmarkPipeline p;
  Landmarks lm;
  std::size_t k = 0;
  for (auto _ : state) {
    p.run(scans[k++ % scans.size()], lm);
    benchmark::DoNotOptimize(lm.lines.data());
  }
}
BENCHMARK(BM_PipelineTrajectory)->Unit(benchmark::kMicrosecond);

// Each pose of the laboratory trajectory separately: bench/run.sh reports the median and the
// 90th percentile over the 50 scans.
void BM_PipelineLabPose(benchmark::State& state) {
  const Scan scan = labScan(361, static_cast<int>(state.range(0)));
  LandmarkPipeline p;
  Landmarks lm;
  for (auto _ : state) {
    p.run(scan, lm);
    benchmark::DoNotOptimize(lm.lines.data());
  }
  state.counters["landmarks"] = static_cast<double>(lm.size());
}
BENCHMARK(BM_PipelineLabPose)->DenseRange(0, 49)->MinTime(0.05)->Unit(benchmark::kMicrosecond);

// The whole extractor from a PCL cloud (cloud -> scan conversion included).
void BM_ExtractorFromCloud(benchmark::State& state) {
  const Scan scan = labScan(361);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(scan.beams());
  for (std::size_t i = 0; i < scan.beams(); ++i)
    (*cloud)[i].x = (*cloud)[i].y = (*cloud)[i].z = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < scan.readings(); ++k) {
    auto& q = (*cloud)[scan.beam[k]];
    q.x = static_cast<float>(scan.x[k]);
    q.y = static_cast<float>(scan.y[k]);
    q.z = 0;
  }
  LandmarkExtractor<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  Landmarks lm;
  for (auto _ : state) {
    ex.extract(lm);
    benchmark::DoNotOptimize(lm.lines.data());
  }
}
BENCHMARK(BM_ExtractorFromCloud)->Unit(benchmark::kMicrosecond);

// The library's extraction path as the command runs it: the scans of data/laboratory (PCD,
// PointLaser clouds as read) or of the 361-beam CSAIL excerpt (CARMEN records), each in turn
// through ScanExtractor (building the scan, then the pipeline). Arg 0: the laboratory, 1: CSAIL.
// With Arg(…)->Name(…/build) only the scan is built.
std::vector<io::ScanInput> readInputs(const std::string& path) {
  std::vector<io::ScanInput> all;
  io::ReadOptions ro;
  std::vector<std::string> files;
  if (path.size() > 4 && path.substr(path.size() - 4) == ".log") {
    files.push_back(path);
  } else {
    for (int i = 0; i < 10; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "/scan_%04d.pcd", i);
      files.push_back(path + name);
    }
  }
  for (const auto& f : files)
    io::readScans(
        f, ro, [&](io::ScanInput& in) { all.push_back(in); },
        [](const std::string&, const std::string&) { return true; });
  return all;
}

void BM_ScanExtractor(benchmark::State& state) {
  const bool csail = state.range(0) == 1, build_only = state.range(1) == 1;
  const auto inputs =
      readInputs(csail ? std::string(SCANFEAT_DATA_DIR) + "/carmen/csail-corrected-excerpt.log"
                       : std::string(SCANFEAT_DATA_DIR) + "/laboratory");
  if (inputs.empty()) {
    state.SkipWithError("no scans read");
    return;
  }
  ScanExtractor ex;
  Landmarks lm;
  std::size_t k = 0;
  for (auto _ : state) {
    const io::ScanInput& in = inputs[k++ % inputs.size()];
    if (build_only)
      benchmark::DoNotOptimize(in.polar() ? ex.buildScan(in.record, std::nullopt)
                                          : ex.buildScan(*in.cloud, std::nullopt));
    else
      benchmark::DoNotOptimize(in.polar() ? ex.extract(in.record, std::nullopt, lm)
                                          : ex.extract(*in.cloud, std::nullopt, lm));
  }
  state.SetLabel(std::string(csail ? "csail" : "laboratory") + (build_only ? ", scan only" : ""));
}
BENCHMARK(BM_ScanExtractor)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_Breakpoints(benchmark::State& state) {
  const Scan scan = labScan(361);
  BreakpointSegmentation seg;
  for (auto _ : state) {
    segmentAdaptiveBreakpoints(scan, BreakpointParams(), NoiseModel(), seg);
    benchmark::DoNotOptimize(seg.clusters.data());
  }
}
BENCHMARK(BM_Breakpoints)->Unit(benchmark::kMicrosecond);

// Every segmenter on the 361-beam laboratory scan (target: <= 5 us each).
void BM_Segmenter(benchmark::State& state) {
  const Scan scan = labScan(361);
  SegmenterParams p;
  p.kind = allKinds<SegmenterKind>()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(toString(p.kind));
  BreakpointSegmentation seg;
  for (auto _ : state) {
    runSegmenter(scan, p, NoiseModel(), seg);
    benchmark::DoNotOptimize(seg.clusters.data());
  }
}
BENCHMARK(BM_Segmenter)->DenseRange(0, 6)->Unit(benchmark::kMicrosecond);

// Every segmenter over the 60 real 361-beam scans of the bundled CSAIL and MIT excerpts in
// turn: cluttered offices, so many more segments (and Kalman restarts) than the laboratory.
void BM_SegmenterRealScans(benchmark::State& state) {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> out;
    for (const char* log : {"csail-corrected-excerpt.log", "mit-csail-robotlaser1-excerpt.log"})
      io::readScans(
          std::string(SCANFEAT_DATA_DIR "/carmen/") + log, io::ReadOptions(),
          [&](io::ScanInput& in) {
            Scan s;
            if (scanFromRanges(in.record.ranges, in.record.angle_min, in.record.angle_increment, s)
                    .ok())
              out.push_back(std::move(s));
          },
          [](const std::string&, const std::string&) { return true; });
    return out;
  }();
  if (scans.empty()) {
    state.SkipWithError("no scans in " SCANFEAT_DATA_DIR "/carmen");
    return;
  }
  SegmenterParams p;
  p.kind = allKinds<SegmenterKind>()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(toString(p.kind));
  BreakpointSegmentation seg;
  std::size_t k = 0;
  for (auto _ : state) {
    runSegmenter(scans[k++ % scans.size()], p, NoiseModel(), seg);
    benchmark::DoNotOptimize(seg.clusters.data());
  }
}
BENCHMARK(BM_SegmenterRealScans)->DenseRange(0, 6)->Unit(benchmark::kMicrosecond);

void BM_Curvature(benchmark::State& state) {
  const Scan scan = labScan(361);
  BreakpointSegmentation seg;
  segmentAdaptiveBreakpoints(scan, BreakpointParams(), NoiseModel(), seg);
  CurvatureProfile prof;
  for (auto _ : state) {
    computeAdaptiveCurvature(scan, seg.clusters, CurvatureParams(), prof);
    benchmark::DoNotOptimize(prof.kappa.data());
  }
}
BENCHMARK(BM_Curvature)->Unit(benchmark::kMicrosecond);

void BM_LineFit50(benchmark::State& state) {
  const Scan scan = labScan(361);
  for (auto _ : state) benchmark::DoNotOptimize(fitLineTLS(scan, 20, 69, NoiseModel()));
}
BENCHMARK(BM_LineFit50)->Unit(benchmark::kNanosecond);

void BM_CircleFit50(benchmark::State& state) {
  std::vector<double> x, y, r, phi;
  for (int i = 0; i < 50; ++i) {
    const double t = deg2rad(-60 + 2.4 * i);
    x.push_back(2.5 - 0.3 * std::cos(t) + 0.003 * std::sin(7.0 * i));
    y.push_back(0.4 + 0.3 * std::sin(t));
    r.push_back(std::hypot(x.back(), y.back()));
    phi.push_back(std::atan2(y.back(), x.back()));
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fitCircleLM(x.data(), y.data(), r.data(), phi.data(), 50, NoiseModel()));
}
BENCHMARK(BM_CircleFit50)->Unit(benchmark::kNanosecond);

// Every fitter on 50 points (target: <= 2 us each).
struct Fifty {
  std::vector<double> x, y, r, phi;
  explicit Fifty(bool arc) {
    for (int i = 0; i < 50; ++i) {
      const double t = deg2rad(-60 + 2.4 * i), wobble = 0.003 * std::sin(7.0 * i);
      const double px = arc ? 2.5 - (0.3 + wobble) * std::cos(t) : 2.0 + wobble;
      const double py = arc ? 0.4 + (0.3 + wobble) * std::sin(t) : -1.0 + 0.04 * i;
      x.push_back(px);
      y.push_back(py);
      r.push_back(std::hypot(px, py));
      phi.push_back(std::atan2(py, px));
    }
  }
};
template <typename F>
void fitterBench(benchmark::State& state, bool arc, F fn) {
  const Fifty p(arc);
  for (auto _ : state) benchmark::DoNotOptimize(fn(p));
}
BENCHMARK_CAPTURE(fitterBench, line_tls, false, [](const Fifty& p) {
  return fitLineTLS(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), 50, NoiseModel());
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, line_lrm, false, [](const Fifty& p) {
  return fitLineLRM(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, line_siadat, false, [](const Fifty& p) {
  return fitLineSiadat(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, line_svd, false, [](const Fifty& p) {
  return fitLineSVD(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, line_qr, false, [](const Fifty& p) {
  return fitLineQR(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, circle_vandorpe, true, [](const Fifty& p) {
  return fitCircleVandorpe(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, circle_gander_algebraic, true, [](const Fifty& p) {
  return fitCircleGanderAlgebraic(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, circle_gander_geometric, true, [](const Fifty& p) {
  return fitCircleGanderGeometric(p.x.data(), p.y.data(), p.r.data(), p.phi.data(), 50,
                                  NoiseModel());
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, ellipse_halir_flusser, true, [](const Fifty& p) {
  return fitEllipseHalirFlusser(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
// The geometric ellipse fit on 50 readings of a real ellipse (semi-axes 0.5 and 0.3 m, 216 deg of
// arc): on the circle arc above it is ill-posed (a = b leaves the orientation free) and slow.
struct EllipseArc {
  std::vector<double> x, y, r, phi;
  EllipseArc() {
    for (int i = 0; i < 50; ++i) {
      const double t = deg2rad(-108 + 216.0 * i / 49), wobble = 0.003 * std::sin(7.0 * i);
      const double ex = (0.5 + wobble) * std::cos(t), ey = (0.3 + wobble) * std::sin(t);
      x.push_back(3.0 + ex * std::cos(0.35) - ey * std::sin(0.35));
      y.push_back(0.5 + ex * std::sin(0.35) + ey * std::cos(0.35));
      r.push_back(std::hypot(x.back(), y.back()));
      phi.push_back(std::atan2(y.back(), x.back()));
    }
  }
};
static void BM_EllipseGanderGeometric(benchmark::State& state) {
  const EllipseArc e;
  for (auto _ : state)
    benchmark::DoNotOptimize(fitEllipseGanderGeometric(e.x.data(), e.y.data(), 50));
}
BENCHMARK(BM_EllipseGanderGeometric)->Unit(benchmark::kNanosecond);
// The range-residual ellipse fit with its covariance, on the same arc.
static void BM_EllipseRange(benchmark::State& state) {
  const EllipseArc e;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fitEllipseRange(e.x.data(), e.y.data(), e.r.data(), e.phi.data(), 50, NoiseModel()));
}
BENCHMARK(BM_EllipseRange)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, inscribed_angle, true, [](const Fifty& p) {
  return inscribedAngleVariance(p.x.data(), p.y.data(), 50);
})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(fitterBench, circle_guivant, true, [](const Fifty& p) {
  return fitCircleGuivant(p.r.data(), p.phi.data(), 50, GuivantCentre::nearest);
})->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
