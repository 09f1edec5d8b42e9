// SPDX-License-Identifier: BSD-3-Clause
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scanfeat/fitting/circle_fitters.h"
#include "scanfeat/fitting/fit_by_method.h"
#include "scanfeat/io/config.h"
#include "scanfeat/io/json.h"
#include "scanfeat/io/pcd.h"
#include "scanfeat/math.h"

using namespace scanfeat;
namespace fs = std::filesystem;

namespace {
std::string tmp(const std::string& name) {
  return (fs::temp_directory_path() / ("scanfeat_test_" + name)).string();
}
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST(Pcd, RoundTripKeepsNoReturnsAndBearings) {
  pcl::PointCloud<PointLaser> c;
  for (int i = 0; i < 5; ++i) {
    PointLaser p;
    p.bearing = 0.1f * i;
    p.range = 2.f;
    p.x = 2 * std::cos(p.bearing);
    p.y = 2 * std::sin(p.bearing);
    p.z = 0;
    p.intensity = 7;
    c.push_back(p);
  }
  c[2].x = c[2].y = c[2].z = c[2].range = std::numeric_limits<float>::quiet_NaN();
  for (bool binary : {true, false}) {
    const std::string f = tmp(binary ? "rt_bin.pcd" : "rt_ascii.pcd");
    ASSERT_TRUE(io::writeScanPcd(f, c, binary).ok());
    pcl::PointCloud<PointLaser> d;
    ASSERT_TRUE(io::readScanPcd(f, d).ok());
    ASSERT_EQ(d.size(), 5u);
    EXPECT_TRUE(std::isnan(d[2].x));
    EXPECT_FLOAT_EQ(d[2].bearing, 0.2f);
    EXPECT_FLOAT_EQ(d[4].x, c[4].x);
    EXPECT_FLOAT_EQ(d[4].intensity, 7.f);
  }
}

TEST(Pcd, BinaryDataMayBeginWithAnyByte) {
  // '#' opens a comment in the header; as the first byte of binary data it is just data.
  pcl::PointCloud<PointLaser> c;
  for (int i = 0; i < 3; ++i) {
    PointLaser p;
    std::uint32_t bits = 0x3f800023u;  // 1.0000042f: little-endian, its first byte is '#'
    std::memcpy(&p.x, &bits, sizeof bits);
    p.y = 0.5f * i;
    p.z = 0;
    p.range = std::hypot(p.x, p.y);
    p.bearing = std::atan2(p.y, p.x);
    p.intensity = 0;
    c.push_back(p);
  }
  const std::string f = tmp("hash_first.pcd");
  ASSERT_TRUE(io::writeScanPcd(f, c, true).ok());
  pcl::PointCloud<PointLaser> d;
  const Status st = io::readScanPcd(f, d);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].x, c[0].x);
  EXPECT_FLOAT_EQ(d[2].y, 1.0f);
}

TEST(Pcd, ReadsAnyCloudWithXY) {
  const std::string f = tmp("xy.pcd");
  write(f,
        "VERSION 0.7\nFIELDS x y\nSIZE 8 8\nTYPE F F\nCOUNT 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA "
        "ascii\n1 0\n1 0.1\nnan nan\n");
  pcl::PointCloud<PointLaser> d;
  ASSERT_TRUE(io::readScanPcd(f, d).ok());
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NEAR(d[1].range, std::hypot(1.0, 0.1), 1e-6);
  EXPECT_TRUE(std::isnan(d[1].bearing));  // estimated later from x, y
}

TEST(Pcd, BadFilesGiveReasons) {
  pcl::PointCloud<PointLaser> d;
  EXPECT_NE(io::readScanPcd(tmp("does_not_exist.pcd"), d).message.find("cannot open"),
            std::string::npos);
  const std::string a = tmp("not_pcd.pcd");
  write(a, "hello world\n");
  EXPECT_NE(io::readScanPcd(a, d).message.find("not a PCD"), std::string::npos);
  const std::string b = tmp("no_xy.pcd");
  write(b,
        "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
        "ascii\n1 2\n");
  EXPECT_NE(io::readScanPcd(b, d).message.find("no x and y"), std::string::npos);
  const std::string c = tmp("trunc.pcd");
  write(c,
        "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1000\nHEIGHT 1\nPOINTS "
        "1000\nDATA binary\n1234");
  EXPECT_NE(io::readScanPcd(c, d).message.find("truncated"), std::string::npos);
  const std::string h = tmp("huge.pcd");
  write(h,
        "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1000000000000\nHEIGHT "
        "1\nPOINTS 1000000000000\nDATA ascii\n1 2\n");
  EXPECT_NE(io::readScanPcd(h, d).message.find(
                "claims 1000000000000 x 1 points, more than a scan may have"),
            std::string::npos);
  const auto reason = [&](const std::string& text) {
    const std::string f = tmp("header.pcd");
    write(f, text);
    return io::readScanPcd(f, d).message;
  };
  // Headers PCL's own reader would crash on or misread.
  EXPECT_NE(reason("# only a comment\n1 2 3\n").find("line 2: unexpected '1'"), std::string::npos);
  EXPECT_NE(reason("# c\nVERSION 0.7\n").find("no DATA line"), std::string::npos);
  EXPECT_NE(reason("VERSION 0.7\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n").find("no FIELDS line"),
            std::string::npos);
  EXPECT_NE(reason("FIELDS x y\nSIZE 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n")
                .find("same number of fields"),
            std::string::npos);
  EXPECT_NE(reason("FIELDS x y\nSIZE 4 3\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n")
                .find("TYPE F with SIZE 3"),
            std::string::npos);
  EXPECT_NE(reason("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2\n")
                .find("POINTS (3) is not WIDTH x HEIGHT (2)"),
            std::string::npos);
  EXPECT_NE(reason("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH -2\nHEIGHT 1\nDATA ascii\n")
                .find("WIDTH must be"),
            std::string::npos);
  EXPECT_NE(
      reason("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA lzma\n").find("DATA must be"),
      std::string::npos);
}

TEST(Json, RoundTrip) {
  Landmarks lm;
  LineSegment l;
  l.theta = 0.5;
  l.d = 2;
  l.cov << 1, 2, 2, 5;
  l.p0 << 1, 2;
  l.p1 << 3, 4;
  l.first = 3;
  l.last = 40;
  l.n = 36;
  l.rms = 0.008;
  lm.lines.push_back(l);
  CircleSegment c;
  c.xc = 1;
  c.rho = 0.3;
  c.n = 12;
  c.rms = 0.004;
  c.cov = Eigen::Matrix3d::Identity();
  lm.circles.push_back(c);
  Corner k;
  k.type = CornerType::virtual_corner;
  k.x = 4;
  k.line_a = 0;
  k.line_b = 3;
  lm.corners.push_back(k);
  Edge e;
  e.index = 17;
  e.line = 0;
  lm.edges.push_back(e);
  io::ScanRecord rec;
  rec.source = "a.pcd";
  rec.scan = 2;
  rec.beams = 361;
  const std::string line = io::toJsonLine(rec, lm);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_NE(line.find("\"stamp\":null"), std::string::npos);
  io::ScanRecord r2;
  Landmarks l2;
  ASSERT_TRUE(io::fromJsonLine(line, r2, l2).ok());
  EXPECT_EQ(r2.source, "a.pcd");
  EXPECT_EQ(r2.scan, 2);
  ASSERT_EQ(l2.lines.size(), 1u);
  EXPECT_EQ(l2.lines[0].cov(1, 1), 5);
  EXPECT_EQ(l2.lines[0].last, 40);
  EXPECT_EQ(l2.corners[0].type, CornerType::virtual_corner);
  EXPECT_EQ(l2.edges[0].index, 17);
  // Schema 2: the version, reading counts and residuals, a corner's and an edge's lines.
  EXPECT_NE(line.find("\"schema\":" + std::to_string(io::kJsonSchemaVersion)), std::string::npos);
  EXPECT_EQ(l2.lines[0].n, 36);
  EXPECT_EQ(l2.lines[0].rms, 0.008);
  EXPECT_EQ(l2.circles[0].n, 12);
  EXPECT_EQ(l2.circles[0].rms, 0.004);
  EXPECT_EQ(l2.corners[0].line_a, 0);
  EXPECT_EQ(l2.corners[0].line_b, 3);
  EXPECT_EQ(l2.edges[0].line, 0);
  EXPECT_FALSE(io::fromJsonLine("{\"lines\": [{\"theta\": 1}]}", r2, l2).ok());
  EXPECT_FALSE(io::fromJsonLine("not json", r2, l2).ok());
}

// The direct writer must produce valid JSON whose numbers read back bit for bit, escape
// awkward source names, and keep the pose.
TEST(Json, WriterRoundTripsExactlyAndEscapes) {
  Landmarks lm;
  LineSegment l;
  l.theta = 0.1 + 1e-17;
  l.d = 1.0 / 3.0;
  l.cov << 1e-300, -2.5e-7, -2.5e-7, 4.0;
  lm.lines.push_back(l);
  Edge e;
  e.x = std::numeric_limits<double>::quiet_NaN();  // never produced; written as null, not garbage
  lm.edges.push_back(e);
  io::ScanRecord rec;
  rec.source = "odd \"name\"\\\t.log";
  rec.stamp = 1234567890.123456;
  rec.pose = std::array<double, 3>{1.5, -2.0, 3.0};
  const std::string line = io::toJsonLine(rec, lm);
  const auto j = nlohmann::json::parse(line);  // throws on invalid JSON
  EXPECT_EQ(j["source"].get<std::string>(), rec.source);
  EXPECT_EQ(j["stamp"].get<double>(), *rec.stamp);
  EXPECT_TRUE(j["edges"][0]["x"].is_null());
  EXPECT_TRUE(j["pose"][1].is_number_float());
  io::ScanRecord r2;
  Landmarks l2;
  lm.edges.clear();
  ASSERT_TRUE(io::fromJsonLine(io::toJsonLine(rec, lm), r2, l2).ok());
  EXPECT_EQ(l2.lines[0].theta, l.theta);
  EXPECT_EQ(l2.lines[0].d, l.d);
  EXPECT_EQ(l2.lines[0].cov(0, 0), 1e-300);
  ASSERT_TRUE(r2.pose.has_value());
  EXPECT_EQ((*r2.pose)[1], -2.0);
}

TEST(Config, YamlOverlaysAndValidatesByKey) {
  LandmarkParams p;
  ASSERT_TRUE(
      io::parseParamsYaml("noise:\n  sigma_range: 0.02\nbreakpoints:\n  lambda_deg: 12\n", p).ok());
  EXPECT_DOUBLE_EQ(p.noise.sigma_range, 0.02);
  EXPECT_NEAR(p.segmenter.breakpoints.lambda, deg2rad(12), 1e-12);
  EXPECT_EQ(p.lines.min_points, 6);  // untouched defaults stay
  Status s = io::parseParamsYaml("lines:\n  min_pts: 3\n", p);
  EXPECT_NE(s.message.find("lines.min_pts"), std::string::npos);
  s = io::parseParamsYaml("foo: {a: 1}\n", p);
  EXPECT_NE(s.message.find("unknown configuration section 'foo'"), std::string::npos);
  s = io::parseParamsYaml("lines:\n  min_points: many\n", p);
  EXPECT_NE(s.message.find("lines.min_points"), std::string::npos);
  s = io::parseParamsYaml("noise:\n  sigma_range: -1\n", p);
  EXPECT_NE(s.message.find("noise.sigma_range"), std::string::npos);
  EXPECT_DOUBLE_EQ(p.noise.sigma_range, 0.02);  // a failed load leaves the parameters alone
  s = io::parseParamsYaml("noise: [1, 2\n", p);
  EXPECT_NE(s.message.find("YAML"), std::string::npos);
  // Every key printed by paramsToYaml parses back to the same values.
  LandmarkParams q;
  q.curvature.k_max = 12;
  q.corners.virtual_corners = false;
  LandmarkParams r;
  ASSERT_TRUE(io::parseParamsYaml(io::paramsToYaml(q), r).ok());
  EXPECT_EQ(r.curvature.k_max, 12);
  EXPECT_FALSE(r.corners.virtual_corners);
  EXPECT_NEAR(r.corners.min_angle, q.corners.min_angle, 1e-9);
  // Circle residuals by name; the range residual is the default.
  LandmarkParams c;
  EXPECT_EQ(c.circles.fit.residual, CircleFitOptions::Residual::range);
  ASSERT_TRUE(io::parseParamsYaml("circles:\n  residual: geometric\n", c).ok());
  EXPECT_EQ(c.circles.fit.residual, CircleFitOptions::Residual::geometric);
  s = io::parseParamsYaml("circles:\n  residual: polar\n", c);
  EXPECT_NE(s.message.find("circles.residual"), std::string::npos) << s.message;
  ASSERT_TRUE(io::parseParamsYaml("circles:\n  ellipse_method: range\n", c).ok());
  EXPECT_EQ(c.circles.ellipse_method, EllipseFitter::range);
  // Switches that are on by default, turned off by their key, and printed; a value that is no
  // bool names the key.
  auto onTurnedOffAndPrinted = [&](const std::string& key, auto get) {
    SCOPED_TRACE(key);
    const std::string section = key.substr(0, key.find('.')), name = key.substr(key.find('.') + 1);
    EXPECT_TRUE(get(c));
    ASSERT_TRUE(io::parseParamsYaml(section + ":\n  " + name + ": false\n", c).ok());
    EXPECT_FALSE(get(c));
    LandmarkParams printed;
    ASSERT_TRUE(io::parseParamsYaml(io::paramsToYaml(c), printed).ok());
    EXPECT_FALSE(get(printed));
    const Status wrong = io::parseParamsYaml(section + ":\n  " + name + ": maybe\n", printed);
    EXPECT_FALSE(wrong.ok());
    EXPECT_NE(wrong.message.find(key), std::string::npos) << wrong.message;
  };
  onTurnedOffAndPrinted("circles.small_objects",
                        [](const LandmarkParams& p) { return p.circles.small_objects; });
  onTurnedOffAndPrinted("circles.skip_grazing_faces",
                        [](const LandmarkParams& p) { return p.circles.skip_grazing_faces; });
  onTurnedOffAndPrinted("circles.second_order_covariance",
                        [](const LandmarkParams& p) { return p.circles.second_order_covariance; });
  onTurnedOffAndPrinted("circles.fitted_selection",
                        [](const LandmarkParams& p) { return p.circles.fitted_selection; });
  onTurnedOffAndPrinted("edges.skip_mixed_end",
                        [](const LandmarkParams& p) { return p.edges.skip_mixed_end; });
  onTurnedOffAndPrinted("edges.skip_grazing_faces",
                        [](const LandmarkParams& p) { return p.edges.skip_grazing_faces; });
  // The circles' near-half test: -0.5 by default, set and printed.
  EXPECT_DOUBLE_EQ(c.circles.min_facing_cosine, -0.5);
  ASSERT_TRUE(io::parseParamsYaml("circles:\n  min_facing_cosine: -1\n", c).ok());
  EXPECT_DOUBLE_EQ(c.circles.min_facing_cosine, -1.0);
  LandmarkParams e;
  ASSERT_TRUE(io::parseParamsYaml(io::paramsToYaml(c), e).ok());
  EXPECT_DOUBLE_EQ(e.circles.min_facing_cosine, -1.0);
  EXPECT_FALSE(io::parseParamsYaml("circles:\n  min_facing_cosine: 2\n", c).ok());
  // The mixed-pixel prior: 0.3 by default, set and printed; a certainty is no prior.
  EXPECT_DOUBLE_EQ(LandmarkParams().noise.mixed_pixel_probability, 0.3);
  ASSERT_TRUE(io::parseParamsYaml("noise:\n  mixed_pixel_probability: 0\n", c).ok());
  LandmarkParams f;
  ASSERT_TRUE(io::parseParamsYaml(io::paramsToYaml(c), f).ok());
  EXPECT_DOUBLE_EQ(f.noise.mixed_pixel_probability, 0.0);
  EXPECT_FALSE(io::parseParamsYaml("noise:\n  mixed_pixel_probability: 1\n", c).ok());
  // The virtual corners' uncertainty limit: 0.1 m by default, set and printed.
  EXPECT_EQ(LandmarkParams().corners.virtual_max_sigma, 0.1);
  ASSERT_TRUE(io::parseParamsYaml("corners:\n  virtual_max_sigma: 0.25\n", c).ok());
  EXPECT_EQ(c.corners.virtual_max_sigma, 0.25);
  LandmarkParams d;
  ASSERT_TRUE(io::parseParamsYaml(io::paramsToYaml(c), d).ok());
  EXPECT_EQ(d.corners.virtual_max_sigma, 0.25);
  EXPECT_FALSE(io::parseParamsYaml("corners:\n  virtual_max_sigma: -1\n", c).ok());
}

// A landmark's "intensity" is the mean of its beams' intensities, round the end of a full-circle
// scan when first > last, and absent without intensities.
TEST(Json, LandmarksCarryTheirBeamsMeanIntensity) {
  Landmarks lm;
  LineSegment l;
  l.first = 1, l.last = 3;
  lm.lines.push_back(l);
  l.first = 4, l.last = 0;  // across the seam: beams 4 and 0
  lm.lines.push_back(l);
  Edge e;
  e.index = 2;
  lm.edges.push_back(e);
  const std::vector<float> inten = {10, 20, std::nanf(""), 40, 50};
  io::ScanRecord rec;
  rec.intensities = &inten;
  const auto j = nlohmann::json::parse(io::toJsonLine(rec, lm));
  EXPECT_DOUBLE_EQ(j["lines"][0]["intensity"].get<double>(), 30.0);  // 20 and 40 (NaN left out)
  EXPECT_DOUBLE_EQ(j["lines"][1]["intensity"].get<double>(), 30.0);  // 50 and 10
  EXPECT_FALSE(j["edges"][0].contains("intensity"));                 // only a NaN
  rec.intensities = nullptr;
  EXPECT_FALSE(nlohmann::json::parse(io::toJsonLine(rec, lm))["lines"][0].contains("intensity"));
}

// The registry (kinds.h): every registered segmenter has its name, its configuration section
// with each of its fields (degrees where marked), and runs by kind.
TEST(Registry, EverySegmenterIsNamedConfiguredAndRun) {
  int count = 0;
  auto check = [&](SegmenterKind kind, const char* id, auto member) {
    ++count;
    SegmenterKind parsed = SegmenterKind::abd;
    ASSERT_TRUE(fromString(id, parsed)) << id;
    EXPECT_EQ(parsed, kind);
    EXPECT_STREQ(toString(kind), id);
    using Params = std::decay_t<decltype(LandmarkParams().segmenter.*member)>;
    ASSERT_FALSE(Params::fields().empty()) << id;
    for (const ParamField<Params>& f : Params::fields()) {
      LandmarkParams p;
      const double stored = p.segmenter.*member.*f.member;
      // Half the default, written as a file has it (degrees where marked).
      const double written = 0.5 * (f.degrees ? rad2deg(stored) : stored);
      std::ostringstream os;
      os.precision(17);
      os << id << ":\n  " << f.key << ": " << written;
      ASSERT_TRUE(io::parseParamsYaml(os.str(), p).ok()) << os.str();
      const double expect = f.degrees ? deg2rad(written) : written;
      EXPECT_NEAR(p.segmenter.*member.*f.member, expect, 1e-12 * std::fabs(expect))
          << id << "." << f.key;
      EXPECT_NE(io::paramsToYaml(p).find(std::string(f.key) + ":"), std::string::npos);
    }
    // Run by kind on a two-wall scan: two clusters apart at the jump.
    LandmarkParams p;
    p.segmenter.kind = kind;
    std::vector<double> ranges(181, 2.0);
    for (int i = 90; i < 181; ++i) ranges[i] = 4.0;
    Scan scan;
    ASSERT_TRUE(scanFromRanges(ranges.data(), ranges.size(), -kPi / 2, kPi / 180, scan).ok());
    ASSERT_TRUE(p.segmenter.validate(scan.angle_increment).ok()) << id;
    BreakpointSegmentation seg;
    runSegmenter(scan, p.segmenter, p.noise, seg);
    EXPECT_GE(seg.clusters.size(), 2u) << id;
  };
#define SCANFEAT_CHECK(id, Params) check(SegmenterKind::id, #id, &SegmenterParams::id);
  SCANFEAT_SEGMENTERS(SCANFEAT_CHECK)
#undef SCANFEAT_CHECK
  EXPECT_EQ(count + 1, static_cast<int>(allKinds<SegmenterKind>().size()));  // + the ABD
}

// Every registered fitter has its name and fits by kind: a noise-free line and circle exactly.
TEST(Registry, EveryFitterIsNamedAndFits) {
  std::vector<double> x, y, r, phi;
  for (int i = 0; i < 40; ++i) {  // the line x = 2 (theta 0, d 2), seen from the origin
    phi.push_back(-0.4 + 0.02 * i);
    r.push_back(2.0 / std::cos(phi.back()));
    x.push_back(r.back() * std::cos(phi.back()));
    y.push_back(r.back() * std::sin(phi.back()));
  }
  NoiseModel noise;
  for (LineFitter m : allKinds<LineFitter>()) {
    LineFitter parsed = LineFitter::qr;
    ASSERT_TRUE(fromString(toString(m), parsed));
    EXPECT_EQ(parsed, m);
    const LineFit f = fitLineBy(m, x.data(), y.data(), r.data(), phi.data(), 40, noise);
    ASSERT_TRUE(f.status.ok()) << toString(m);
    EXPECT_NEAR(std::fabs(wrapAngle(f.theta)), 0.0, 1e-9) << toString(m);
    EXPECT_NEAR(f.d, 2.0, 1e-9) << toString(m);
  }
  x.clear(), y.clear(), r.clear(), phi.clear();
  const double cx = 3.0, cy = 0.5, rho = 0.4;
  for (int i = 0; i < 31; ++i) {  // the near side of the circle, as a scanner sees it
    const double a = kPi - 1.0 + 2.0 * i / 30.0 + std::atan2(cy, cx);
    x.push_back(cx + rho * std::cos(a));
    y.push_back(cy + rho * std::sin(a));
    r.push_back(std::hypot(x.back(), y.back()));
    phi.push_back(std::atan2(y.back(), x.back()));
  }
  for (CircleFitter m : allKinds<CircleFitter>()) {
    CircleFitter parsed = CircleFitter::lm;
    ASSERT_TRUE(fromString(toString(m), parsed));
    EXPECT_EQ(parsed, m);
    const CircleFit f = fitCircleBy(m, x.data(), y.data(), r.data(), phi.data(), 31, noise);
    ASSERT_TRUE(f.status.ok()) << toString(m);
    if (m == CircleFitter::lm || m == CircleFitter::gander_algebraic ||
        m == CircleFitter::gander_geometric) {
      EXPECT_NEAR(f.xc, cx, 1e-6) << toString(m);
      EXPECT_NEAR(f.yc, cy, 1e-6) << toString(m);
      EXPECT_NEAR(f.rho, rho, 1e-6) << toString(m);
      continue;
    }
    // Vandorpe's and Guivant's fits are approximations (biased by design, test_fitters.cpp):
    // the kind runs the same function on the right arguments.
    const CircleFit direct =
        m == CircleFitter::vandorpe ? fitCircleVandorpe(x.data(), y.data(), 31)
        : m == CircleFitter::guivant
            ? fitCircleGuivant(r.data(), phi.data(), 31, GuivantCentre::nearest)
            : fitCircleGuivant(r.data(), phi.data(), 31, GuivantCentre::mean);
    EXPECT_EQ(f.xc, direct.xc) << toString(m);
    EXPECT_EQ(f.yc, direct.yc) << toString(m);
    EXPECT_EQ(f.rho, direct.rho) << toString(m);
  }
  for (EllipseFitter m : allKinds<EllipseFitter>()) {
    EllipseFitter parsed = EllipseFitter::range;
    ASSERT_TRUE(fromString(toString(m), parsed));
    EXPECT_EQ(parsed, m);
    const EllipseFit f = fitEllipseBy(m, x.data(), y.data(), r.data(), phi.data(), 31);
    ASSERT_TRUE(f.status.ok()) << toString(m);
    EXPECT_NEAR(f.xc, cx, 1e-4) << toString(m);
    EXPECT_NEAR(f.yc, cy, 1e-4) << toString(m);
  }
}
