// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/kinds.h"

#include <utility>

namespace scanfeat {

namespace {

template <typename Kind>
using Names = std::vector<std::pair<Kind, const char*>>;

// The one table per kind: its order is the documented order of the choices.
template <typename Kind>
const Names<Kind>& names();

#define SCANFEAT_NAMED(id, name, ...) {K::id, name},
#define SCANFEAT_SELF_NAMED(id, ...) {K::id, #id},

template <>
const Names<SegmenterKind>& names() {
  using K = SegmenterKind;
  static const Names<K> n = {{K::abd, "abd"}, SCANFEAT_SEGMENTERS(SCANFEAT_SELF_NAMED)};
  return n;
}

template <>
const Names<LineFitter>& names() {
  using K = LineFitter;
  static const Names<K> n = {SCANFEAT_LINE_FITTERS(SCANFEAT_NAMED)};
  return n;
}

template <>
const Names<CircleFitter>& names() {
  using K = CircleFitter;
  static const Names<K> n = {SCANFEAT_CIRCLE_FITTERS(SCANFEAT_NAMED)};
  return n;
}

template <>
const Names<EllipseFitter>& names() {
  using K = EllipseFitter;
  static const Names<K> n = {SCANFEAT_ELLIPSE_FITTERS(SCANFEAT_NAMED)};
  return n;
}
#undef SCANFEAT_NAMED
#undef SCANFEAT_SELF_NAMED

template <>
const Names<PieceClassifier>& names() {
  using K = PieceClassifier;
  static const Names<K> n = {{K::fit, "fit"}, {K::curvature, "curvature"}, {K::iav, "iav"}};
  return n;
}

template <typename Kind>
const char* nameOf(Kind k) {
  for (const auto& [kind, name] : names<Kind>())
    if (kind == k) return name;
  return "?";
}

template <typename Kind>
bool kindOf(const std::string& name, Kind& k) {
  for (const auto& [kind, n] : names<Kind>())
    if (name == n) {
      k = kind;
      return true;
    }
  return false;
}

template <typename Kind>
std::vector<Kind> valuesOf() {
  std::vector<Kind> v;
  for (const auto& kn : names<Kind>()) v.push_back(kn.first);
  return v;
}

}  // namespace

#define SCANFEAT_KIND(Kind)                                                     \
  const char* toString(Kind k) { return nameOf(k); }                            \
  bool fromString(const std::string& name, Kind& k) { return kindOf(name, k); } \
  template <>                                                                   \
  const std::vector<Kind>& allKinds<Kind>() {                                   \
    static const std::vector<Kind> v = valuesOf<Kind>();                        \
    return v;                                                                   \
  }
SCANFEAT_KIND(SegmenterKind)
SCANFEAT_KIND(LineFitter)
SCANFEAT_KIND(CircleFitter)
SCANFEAT_KIND(EllipseFitter)
SCANFEAT_KIND(PieceClassifier)
#undef SCANFEAT_KIND

}  // namespace scanfeat
