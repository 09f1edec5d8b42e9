// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/lmeds.h>
#include <pcl/sample_consensus/ransac.h>

#include "scanfeat/fitting/sac_models.h"
#include "scanfeat/math.h"

using namespace scanfeat;

namespace {
// 70 readings of the wall x cos(0.3) + y sin(0.3) = 2 (sigma 5 mm) and 30 random outliers; or
// the same for a circle (2.5, 0.4), rho 0.3.
template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr withOutliers(bool circle, unsigned seed) {
  typename pcl::PointCloud<PointT>::Ptr c(new pcl::PointCloud<PointT>);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 0.005);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 70; ++i) {
    PointT p;
    if (circle) {
      const double t = deg2rad(100 + 160.0 * i / 69), rr = 0.3 + g(rng);
      p.x = static_cast<float>(2.5 + rr * std::cos(t));
      p.y = static_cast<float>(0.4 + rr * std::sin(t));
    } else {
      const double t = -1.5 + 3.0 * i / 69, e = g(rng);
      p.x = static_cast<float>((2 + e) * std::cos(0.3) - t * std::sin(0.3));
      p.y = static_cast<float>((2 + e) * std::sin(0.3) + t * std::cos(0.3));
    }
    p.z = 0;
    c->push_back(p);
  }
  for (int i = 0; i < 30; ++i) {
    PointT p;
    p.x = static_cast<float>(3 + u(rng));
    p.y = static_cast<float>(u(rng));
    p.z = 0;
    c->push_back(p);
  }
  return c;
}
}  // namespace

template <typename PointT>
class SacModels : public ::testing::Test {};
using SacTypes = ::testing::Types<pcl::PointXYZ, scanfeat::PointLaser>;
TYPED_TEST_SUITE(SacModels, SacTypes);

TYPED_TEST(SacModels, RansacAndLmedsRecoverALineAmongOutliers) {
  const auto cloud = withOutliers<TypeParam>(false, 1);
  auto model = std::make_shared<SampleConsensusModelLine2D<TypeParam>>(cloud);
  pcl::RandomSampleConsensus<TypeParam> ransac(model, 0.02);
  ASSERT_TRUE(ransac.computeModel());
  Eigen::VectorXf sample, c;
  ransac.getModelCoefficients(sample);  // the best 2-point line
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  model->optimizeModelCoefficients(inliers, sample, c);  // TLS on the inliers
  EXPECT_NEAR(wrapAngle(c[0] - 0.3), 0.0, 0.005);
  EXPECT_NEAR(c[1], 2.0, 0.005);
  EXPECT_GE(inliers.size(), 68u);
  EXPECT_LE(inliers.size(), 75u);
  const LineFit f = model->fitInliers(inliers, NoiseModel{0.005, 0.0});
  ASSERT_TRUE(f.status.ok());
  EXPECT_GT(f.cov(0, 0), 0.0);
  pcl::LeastMedianSquares<TypeParam> lmeds(model, 0.02);
  ASSERT_TRUE(lmeds.computeModel());
  lmeds.getModelCoefficients(c);
  EXPECT_NEAR(wrapAngle(c[0] - 0.3), 0.0, 0.02);
  EXPECT_NEAR(c[1], 2.0, 0.02);
}

TYPED_TEST(SacModels, RansacAndLmedsRecoverACircleAmongOutliers) {
  const auto cloud = withOutliers<TypeParam>(true, 2);
  auto model = std::make_shared<SampleConsensusModelCircleLM<TypeParam>>(cloud);
  pcl::RandomSampleConsensus<TypeParam> ransac(model, 0.02);
  ASSERT_TRUE(ransac.computeModel());
  Eigen::VectorXf sample, c;
  ransac.getModelCoefficients(sample);  // the best 3-point circle
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  EXPECT_GE(inliers.size(), 60u);
  model->optimizeModelCoefficients(inliers, sample, c);  // Levenberg-Marquardt on the inliers
  pcl::Indices refined;
  model->selectWithinDistance(c, 0.02, refined);
  EXPECT_GE(refined.size(), 68u);  // the refined circle takes (nearly) all 70 true readings
  EXPECT_LE(refined.size(), 75u);
  EXPECT_NEAR(c[0], 2.5, 0.005);
  EXPECT_NEAR(c[1], 0.4, 0.005);
  EXPECT_NEAR(c[2], 0.3, 0.005);
  pcl::LeastMedianSquares<TypeParam> lmeds(model, 0.02);
  ASSERT_TRUE(lmeds.computeModel());
  lmeds.getModelCoefficients(sample);
  pcl::Indices lm_inliers;
  lmeds.getInliers(lm_inliers);
  Eigen::VectorXf c2;
  model->optimizeModelCoefficients(lm_inliers, sample, c2);
  EXPECT_NEAR(c2[2], 0.3, 0.005);
  // Projection puts the inliers on the circle.
  pcl::PointCloud<TypeParam> proj;
  model->projectPoints(inliers, c, proj, false);
  for (const auto& p : proj) EXPECT_NEAR(std::hypot(p.x - c[0], p.y - c[1]), c[2], 1e-4);
}

// Every line and circle fitter of the study refines the consensus model: RANSAC finds the
// inliers, the chosen fitter fits them (its bias is the fitter's own: the centroid methods
// see a 160 deg arc as a smaller circle).
TYPED_TEST(SacModels, EveryFitterRefinesTheConsensus) {
  const auto lines = withOutliers<TypeParam>(false, 3);
  for (LineFitter m :
       {LineFitter::tls, LineFitter::lrm, LineFitter::siadat, LineFitter::svd, LineFitter::qr}) {
    auto model = std::make_shared<SampleConsensusModelLine2D<TypeParam>>(lines);
    model->setFitter(m);
    pcl::RandomSampleConsensus<TypeParam> ransac(model, 0.02);
    ASSERT_TRUE(ransac.computeModel());
    Eigen::VectorXf sample, c;
    ransac.getModelCoefficients(sample);
    pcl::Indices inliers;
    ransac.getInliers(inliers);
    model->optimizeModelCoefficients(inliers, sample, c);
    EXPECT_NEAR(wrapAngle(c[0] - 0.3), 0.0, 0.005) << static_cast<int>(m);
    EXPECT_NEAR(c[1], 2.0, 0.005) << static_cast<int>(m);
    const LineFit f = model->fitInliers(inliers, NoiseModel{0.005, 0.0});
    ASSERT_TRUE(f.status.ok());
    EXPECT_GT(f.cov(1, 1), 0.0);  // propagated through the fitter where it has no closed form
  }
  const auto circle = withOutliers<TypeParam>(true, 4);
  const std::pair<CircleFitter, double> circles[] = {{CircleFitter::lm, 0.005},
                                                     {CircleFitter::gander_geometric, 0.005},
                                                     {CircleFitter::gander_algebraic, 0.005},
                                                     {CircleFitter::vandorpe, 0.12},
                                                     {CircleFitter::guivant, 0.08},
                                                     {CircleFitter::guivant_mean, 0.08}};
  for (const auto& [m, tol] : circles) {
    auto model = std::make_shared<SampleConsensusModelCircleLM<TypeParam>>(circle);
    model->setFitter(m);
    pcl::LeastMedianSquares<TypeParam> lmeds(model, 0.02);
    ASSERT_TRUE(lmeds.computeModel());
    Eigen::VectorXf sample, c;
    lmeds.getModelCoefficients(sample);
    pcl::Indices inliers;
    lmeds.getInliers(inliers);
    model->optimizeModelCoefficients(inliers, sample, c);
    EXPECT_NEAR(c[2], 0.3, tol) << static_cast<int>(m);
    EXPECT_NEAR(std::hypot(c[0] - 2.5, c[1] - 0.4), 0.0, 2 * tol) << static_cast<int>(m);
  }
}

// An ellipse among outliers: 6-point samples, Sampson distances, both ellipse fitters refining.
TYPED_TEST(SacModels, RansacRecoversAnEllipseAmongOutliers) {
  typename pcl::PointCloud<TypeParam>::Ptr cloud(new pcl::PointCloud<TypeParam>);
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0, 0.003);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const double xc = 3.0, yc = 0.5, a = 0.8, b = 0.4, phi = 0.3;
  for (int i = 0; i < 80; ++i) {
    const double t = deg2rad(90 + 200.0 * i / 79), ex = a * std::cos(t), ey = b * std::sin(t);
    TypeParam p;
    p.x = static_cast<float>(xc + ex * std::cos(phi) - ey * std::sin(phi) + g(rng));
    p.y = static_cast<float>(yc + ex * std::sin(phi) + ey * std::cos(phi) + g(rng));
    p.z = 0;
    cloud->push_back(p);
  }
  for (int i = 0; i < 25; ++i) {
    TypeParam p;
    p.x = static_cast<float>(xc + u(rng));
    p.y = static_cast<float>(yc + u(rng));
    p.z = 0;
    cloud->push_back(p);
  }
  for (auto m :
       {EllipseFitter::halir_flusser, EllipseFitter::gander_geometric, EllipseFitter::range}) {
    auto model = std::make_shared<SampleConsensusModelEllipse2D<TypeParam>>(cloud);
    model->setFitter(m);
    pcl::RandomSampleConsensus<TypeParam> ransac(model, 0.015);
    ransac.setMaxIterations(5000);
    ASSERT_TRUE(ransac.computeModel());
    Eigen::VectorXf sample, c;
    ransac.getModelCoefficients(sample);
    pcl::Indices inliers;
    ransac.getInliers(inliers);
    EXPECT_GE(inliers.size(), 70u);
    model->optimizeModelCoefficients(inliers, sample, c);
    // The fits agree on this arc to 1.5 mm; the realisation of the noise puts a 1 cm short.
    const double tol = 0.015;
    EXPECT_NEAR(c[0], xc, tol);
    EXPECT_NEAR(c[1], yc, tol);
    EXPECT_NEAR(c[2], a, tol);
    EXPECT_NEAR(c[3], b, tol);
    EXPECT_NEAR(std::remainder(c[4] - phi, kPi), 0.0, 0.02);
    const EllipseFit f = model->fitInliers(inliers, NoiseModel{0.003, 0.0});
    ASSERT_TRUE(f.status.ok());
    EXPECT_GT(f.cov(2, 2), 0.0);
    pcl::PointCloud<TypeParam> proj;
    model->projectPoints(inliers, c, proj, false);
    for (const auto& p : proj) EXPECT_NEAR(model->distance(p, c), 0.0, 1e-4);
  }
}

TEST(SacModels, TypesAndCoefficientCountsAreTrue) {
  const auto cloud = withOutliers<pcl::PointXYZ>(false, 1);
  SampleConsensusModelLine2D<pcl::PointXYZ> line(cloud);
  SampleConsensusModelCircleLM<pcl::PointXYZ> circle(cloud);
  SampleConsensusModelEllipse2D<pcl::PointXYZ> ellipse(cloud);
  EXPECT_EQ(line.getModelType(), kSacModelLine2D);
  EXPECT_EQ(line.getModelSize(), 2u);  // (theta, d)
  EXPECT_EQ(line.getSampleSize(), 2u);
  EXPECT_EQ(circle.getModelType(), pcl::SACMODEL_CIRCLE2D);
  EXPECT_EQ(circle.getModelSize(), 3u);  // (x, y, rho), as PCL's circle
  EXPECT_EQ(ellipse.getModelType(), kSacModelEllipse2D);
  EXPECT_EQ(ellipse.getModelSize(), 5u);  // (xc, yc, a, b, phi)
  EXPECT_EQ(ellipse.getSampleSize(), 6u);
  // No value of PCL's own is reused.
  for (int t = pcl::SACMODEL_PLANE; t <= pcl::SACMODEL_ELLIPSE3D; ++t) {
    EXPECT_NE(static_cast<pcl::SacModel>(t), kSacModelLine2D);
    EXPECT_NE(static_cast<pcl::SacModel>(t), kSacModelEllipse2D);
  }
}

TEST(SacModels, ModelCoefficientsRoundTrip) {
  auto cloud = withOutliers<pcl::PointXYZ>(true, 2);
  cloud->header.frame_id = "laser";
  SampleConsensusModelCircleLM<pcl::PointXYZ> circle(cloud);
  Eigen::VectorXf c(3), back;
  c << 2.5f, 0.4f, 0.3f;
  pcl::ModelCoefficients mc;
  circle.getModelCoefficients(c, mc);
  EXPECT_EQ(mc.header.frame_id, "laser");
  ASSERT_EQ(mc.values.size(), 3u);
  EXPECT_EQ(mc.values[2], 0.3f);
  ASSERT_TRUE(circle.setModelCoefficients(mc, back));
  EXPECT_EQ(back, c);
  mc.values.push_back(1.f);  // a count that is not the model's
  EXPECT_FALSE(circle.setModelCoefficients(mc, back));
}

TEST(SacModels, RadiusLimitsAreEnforced) {
  const auto cloud = withOutliers<pcl::PointXYZ>(true, 3);  // rho 0.3
  Eigen::VectorXf c(3);
  c << 2.5f, 0.4f, 0.3f;
  auto model = std::make_shared<SampleConsensusModelCircleLM<pcl::PointXYZ>>(cloud);
  EXPECT_GE(model->countWithinDistance(c, 0.02), 60u);
  model->setRadiusLimits(0.5, 2.0);
  EXPECT_EQ(model->countWithinDistance(c, 0.02), 0u);
  pcl::Indices in;
  model->selectWithinDistance(c, 0.02, in);
  EXPECT_TRUE(in.empty());
  // RANSAC then finds no circle of the allowed radii.
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, 0.02);
  ransac.setMaxIterations(500);
  Eigen::VectorXf found;
  if (ransac.computeModel()) {
    ransac.getModelCoefficients(found);
    EXPECT_GE(found[2], 0.5f);
    pcl::Indices inl;
    ransac.getInliers(inl);
    EXPECT_LT(inl.size(), 60u);  // not the 70-reading arc of radius 0.3
  }
  auto ell = std::make_shared<SampleConsensusModelEllipse2D<pcl::PointXYZ>>(cloud);
  Eigen::VectorXf e(5);
  e << 2.5f, 0.4f, 0.3f, 0.3f, 0.f;
  EXPECT_GE(ell->countWithinDistance(e, 0.02), 60u);
  ell->setRadiusLimits(0.0, 0.25);
  EXPECT_EQ(ell->countWithinDistance(e, 0.02), 0u);
}
