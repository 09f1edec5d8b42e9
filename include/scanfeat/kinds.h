// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file kinds.h
/// The named choices of the library: segmenters, line, circle and ellipse fitters, and the
/// line/curve classifier, with their names in one place (configuration keys, command-line
/// options, labels), as Ceres Solver does for its enumerations.
#include <string>
#include <vector>

namespace scanfeat {

// The registry: one line per method. Adding a segmenter or a fitter is its code (a parameter
// struct, or a fitting function) and one line here; the enumeration, the names, the
// configuration section, the command-line choices, the dispatch and the PCL instantiations
// follow from these lists (docs/architecture.md shows the diff of an example).
//
// X(id, Params): a segmenter after the ABD. `id` is the SegmenterKind value and its name (the
// configuration section, the --segmenter value); `Params` its parameter struct in
// segmentation/segmenters.h, with `name`, `validate`, `fields()` (configuration keys) and
// `segment(scan, common, noise, out)`.
#define SCANFEAT_SEGMENTERS(X)  \
  X(dietmayer, DietmayerParams) \
  X(santos, SantosParams)       \
  X(lee, LeeParams)             \
  X(kf, KalmanBreakpointParams) \
  X(segments, SegmentsParams)   \
  X(ada, AdaParams)
// X(id, "name", function): a fitter. The function is called with the richest of the argument
// lists it accepts: (x, y, r, phi, n, noise[, circle options]), (x, y, r, phi, n) or (x, y, n)
// (fitting/fit_by_method.cpp).
#define SCANFEAT_LINE_FITTERS(X)     \
  X(tls, "tls", fitLineTLS)          \
  X(lrm, "lrm", fitLineLRM)          \
  X(siadat, "siadat", fitLineSiadat) \
  X(svd, "svd", fitLineSVD)          \
  X(qr, "qr", fitLineQR)
#define SCANFEAT_CIRCLE_FITTERS(X)                                  \
  X(lm, "lm", fitCircleLM)                                          \
  X(gander_algebraic, "gander-algebraic", fitCircleGanderAlgebraic) \
  X(gander_geometric, "gander-geometric", fitCircleGanderGeometric) \
  X(vandorpe, "vandorpe", fitCircleVandorpe)                        \
  X(guivant, "guivant", fitCircleGuivantNearest)                    \
  X(guivant_mean, "guivant-mean", fitCircleGuivantMean)
// Ellipses: without covariance the plainest argument list is taken, with covariance
// (x, y, r, phi, n, noise).
#define SCANFEAT_ELLIPSE_FITTERS(X)                                  \
  X(halir_flusser, "halir-flusser", fitEllipseHalirFlusser)          \
  X(gander_geometric, "gander-geometric", fitEllipseGanderGeometric) \
  X(range, "range", fitEllipseRange)

#define SCANFEAT_KIND_VALUE(id, ...) id,
/// The first-stage scan segmenters (segmentation/segmenters.h): the ABD, then the registry's.
enum class SegmenterKind { abd, SCANFEAT_SEGMENTERS(SCANFEAT_KIND_VALUE) };
/// The line fitters (fitting/line_fit.h, fitting/line_fitters.h).
enum class LineFitter { SCANFEAT_LINE_FITTERS(SCANFEAT_KIND_VALUE) };
/// The circle fitters (fitting/circle_fit.h, fitting/circle_fitters.h).
enum class CircleFitter { SCANFEAT_CIRCLE_FITTERS(SCANFEAT_KIND_VALUE) };
/// The ellipse fitters (fitting/ellipse_fit.h).
enum class EllipseFitter { SCANFEAT_ELLIPSE_FITTERS(SCANFEAT_KIND_VALUE) };
#undef SCANFEAT_KIND_VALUE
/// How a piece between corners is told to be a line or a curve (features/curvature_segmentation.h).
enum class PieceClassifier { fit, curvature, iav };

/// The name of a choice: "abd", "tls", "gander-algebraic", "halir-flusser", "iav", ...
const char* toString(SegmenterKind kind);
const char* toString(LineFitter kind);
const char* toString(CircleFitter kind);
const char* toString(EllipseFitter kind);
const char* toString(PieceClassifier kind);

/// The choice of a name; false (and `kind` unchanged) for an unknown name.
bool fromString(const std::string& name, SegmenterKind& kind);
bool fromString(const std::string& name, LineFitter& kind);
bool fromString(const std::string& name, CircleFitter& kind);
bool fromString(const std::string& name, EllipseFitter& kind);
bool fromString(const std::string& name, PieceClassifier& kind);

/// Every value of a kind, in the documented order.
template <typename Kind>
const std::vector<Kind>& allKinds();

/// "a, b, c": the names of every value of a kind, for messages.
template <typename Kind>
std::string kindNames() {
  std::string s;
  for (Kind k : allKinds<Kind>()) s += std::string(s.empty() ? "" : ", ") + toString(k);
  return s;
}

}  // namespace scanfeat
