// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file landmark_pipeline.h
/// The whole curvature-based landmark pipeline on a Scan (non-template core). Buffers are
/// reused across scans, so a warm pipeline does not allocate.
#include <vector>

#include "scanfeat/features/adaptive_curvature.h"
#include "scanfeat/fitting/circle_fit.h"
#include "scanfeat/fitting/ellipse_fit.h"
#include "scanfeat/fitting/line_fit.h"
#include "scanfeat/landmarks/landmark_params.h"
#include "scanfeat/landmarks/landmarks.h"
#include "scanfeat/segmentation/adaptive_breakpoint.h"

namespace scanfeat {

/// A piece of a cluster between corners, with its class after verification.
struct Piece {
  enum class Type { line, curve, rejected };
  int first = 0, last = 0;  ///< compact reading indices
  int cluster = 0;
  Type type = Type::rejected;
  int landmark = -1;  ///< index into Landmarks::lines or Landmarks::circles, or -1
  int fit = -1;  ///< curve pieces: index of the circle fit made when classifying (-1: an ellipse)
  /// A line piece that is likely a round object's: a whole small object leaning to a circle
  /// without the circle's test passing (LandmarkPipeline::smallObject), or a small object read
  /// as a line and a remainder that a circle explains (LandmarkPipeline::markRoundObjectLines).
  /// Its ends may be the object's rims: no edges there, and it makes no virtual corner.
  bool round = false;
};

class LandmarkPipeline {
 public:
  /// Throws std::invalid_argument, naming the bad key, when `params` do not validate.
  explicit LandmarkPipeline(const LandmarkParams& params = {});

  /// Replace the parameters; returns the validation status (parameters kept only if ok).
  Status setParams(const LandmarkParams& params);
  const LandmarkParams& params() const { return params_; }

  /// Extract all landmarks of the scan. Fails (with an empty result) when the scan has fewer
  /// valid readings than the smallest landmark needs or its angular step is incompatible
  /// with the breakpoint parameters.
  Status run(const Scan& scan, Landmarks& out);

  // Intermediate results of the last run, for inspection and rendering.
  const BreakpointSegmentation& segmentation() const { return segmentation_; }
  const CurvatureProfile& curvature() const { return profile_; }
  const std::vector<Piece>& pieces() const { return pieces_; }

 private:
  bool lineConsistent(int first, int last) const;
  bool circleConsistent(int first, int last, CircleFit* fit) const;
  bool algebraicCircleNear(int first, int last, double margin) const;
  bool noWiderThanACircle(int first, int last) const;
  bool circleBeatsTwoLines(int first, int last) const;
  bool noTwoLinesExplainBetter(int first, int last, double rss) const;
  /// CircleRules::fitted_selection on [first, last], with the circle's fit.
  bool fittedCircleBeatsTwoLines(int first, int last, CircleFit* fit) const;
  /// CircleRules::small_objects on [first, last] of `cluster`, with the circle's fit.
  enum class SmallObject { line, circle, round_line };
  SmallObject smallObject(int first, int last, int cluster, CircleFit* fit) const;
  bool curveCandidate(int first, int last) const;
  void weighMixedRims(const Piece& p);
  bool ellipseConsistent(int first, int last) const;
  bool ellipseRuledOut(int first, int last) const;
  void prepareEllipseMoments(const Cluster& c);
  std::size_t curveSearchEnd(std::size_t j, int first) const;
  double meanLineVariance(int first, int last, double cc, double cs, double ss) const;
  void classify(int first, int last, int cluster, int depth);
  bool trimEnds(int first, int last, int cluster, int depth);
  double endResidual(int k, int a, int b) const;
  double endResidual(int k, const LineEstimate& line) const;
  void mergeAdjacentLines(std::size_t begin);
  void refineJunctions(std::size_t begin);
  void extendAlongSparseReadings();
  void fitPieces(Landmarks& out);
  int inFrontOfBeside(int k, int step) const;
  void markRoundObjectLines(const Landmarks& out);
  void findRealCorners(Landmarks& out);
  void nearestWallReadings(const LineSegment& la, const LineSegment& lb, int& ga, int& gb) const;
  bool meetPastWallReadings(const Landmarks& out, std::size_t j, std::size_t& nj, int& ga,
                            int& gb) const;
  void findVirtualCorners(Landmarks& out);
  int clusterOf(int o) const;
  bool heldByPiece(int o) const;
  bool lineGoesOnAt(const LineSegment& line, double c, double sn, int o) const;
  int edgeBeforeMixedPixel(int piece, const LineSegment& line, double c, double sn, int k, int step,
                           const Cluster& cl, double breakpoint_factor) const;
  bool grazingFaceBeyond(const LineSegment& line, double c, double sn, int k, int step) const;
  /// A face through readings a and b, with mid the reading between them (unit direction fx, fy;
  /// length len), and the variances of a's and b's noise along its normal.
  struct GrazingFace {
    int a = -1, mid = -1, b = -1;
    double fx = 0, fy = 0, len = 0, var_a = 0, var_b = 0;
    /// Variance of the face's position along its normal at t (a at 0, b at 1).
    double variance(double t) const { return (1 - t) * (1 - t) * var_a + t * t * var_b; }
  };
  bool grazingFaceThrough(int k, int step, GrazingFace& f) const;
  bool endOnGrazingFace(int first, int last, int cluster) const;
  bool mixedLineEnd(const LineSegment& line, double c, double sn, int k, int step, int first,
                    int last) const;
  void findEdges(Landmarks& out);
  double chi2(int dof) const;
  double rangeVariance() const;

  LandmarkParams params_;
  const Scan* scan_ = nullptr;
  BreakpointSegmentation segmentation_;
  CurvatureProfile profile_;
  std::vector<int> corners_;
  std::vector<char> used_;         // readings held by a piece (extendAlongSparseReadings)
  std::vector<char> round_lines_;  // per line: from a Piece::round (markRoundObjectLines)
  std::vector<int> line_piece_;    // per line: its piece's index in pieces_ (the same)
  std::vector<Piece> raw_, pieces_;
  std::vector<CircleFit> circle_fits_;
  CircleFit circle_fit_;
  std::vector<std::pair<int, int>> fit_range_;  ///< per line landmark: compact fit range
  std::vector<std::pair<int, int>> real_pairs_;
  std::vector<std::pair<double, double>> line_cs_;  ///< cos, sin of each line's theta
  mutable std::vector<double> chi2_table_;
  /// With ellipses on: the current cluster's conic moments about its first reading summed up
  /// to each piece boundary of raw_, so that a union's algebraic ellipse costs O(1).
  std::vector<ConicMoments> conic_prefix_;
  int conic_base_ = 0;
  mutable std::vector<double> sample_xyrp_;  ///< x, y, r, phi of a long run's ellipse test
};

}  // namespace scanfeat
