// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file kinds.h
/// The named choices of the library: segmenters, line, circle and ellipse fitters, and the
/// line/curve classifier, with their names in one place (configuration keys, command-line
/// options, labels), as Ceres Solver does for its enumerations.
#include <string>
#include <vector>

namespace scanfeat {

/// The first-stage scan segmenters (segmentation/segmenters.h).
enum class SegmenterKind { abd, dietmayer, santos, lee, kf, segments, ada };
/// The line fitters (fitting/line_fit.h, fitting/line_fitters.h).
enum class LineFitter { tls, lrm, siadat, svd, qr };
/// The circle fitters (fitting/circle_fit.h, fitting/circle_fitters.h).
enum class CircleFitter { lm, gander_algebraic, gander_geometric, vandorpe, guivant, guivant_mean };
/// The ellipse fitters (fitting/ellipse_fit.h).
enum class EllipseFitter { halir_flusser, gander_geometric, range };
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
