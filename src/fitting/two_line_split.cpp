// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/fitting/two_line_split.h"

#include <cmath>
#include <utility>
#include <vector>

#include "scanfeat/fitting/line_fit.h"

namespace scanfeat {

TwoLineSplit bestTwoLineSplit(const Scan& s, int first, int last, double below, bool first_below) {
  TwoLineSplit best;
  best.rss = below;
  const int lo = first + 2, hi = last - 3;
  if (lo > hi) return best;
  auto left = [&](int k) { return lineResidualFromScan(s, first, k).rss; };
  auto right = [&](int k) { return lineResidualFromScan(s, k + 1, last).rss; };
  // Prefix-sum residuals carry an absolute round-off of a few ulps of the sums: bounds within
  // that of the best are explored rather than pruned.
  const double slack = 64 * std::numeric_limits<double>::epsilon() *
                       (std::fabs(s.sxx[last + 1]) + std::fabs(s.syy[last + 1]));
  thread_local std::vector<std::pair<int, int>> stack;  // reused: no allocation when warm
  stack.clear();
  stack.push_back({lo, hi});
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b - a < 8) {
      for (int k = a; k <= b; ++k) {
        const double rss = left(k) + right(k);
        if (rss < best.rss) {
          best.rss = rss;
          best.split = k;
          if (first_below) return best;
        }
      }
      continue;
    }
    if (left(a) + right(b) > best.rss + slack) continue;
    const int mid = a + (b - a) / 2;
    stack.push_back({mid + 1, b});  // the left half first: the leftmost minimum wins
    stack.push_back({a, mid});
  }
  return best;
}

}  // namespace scanfeat
