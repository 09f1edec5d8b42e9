// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file two_line_split.h
/// The best split of a run of scan readings into two lines, the alternative a curve or a
/// single line is tested against.
#include <limits>

#include "scanfeat/scan.h"

namespace scanfeat {

/// A split of readings [first, last] after reading `split` into two total-least-squares lines.
struct TwoLineSplit {
  double rss = std::numeric_limits<double>::infinity();  ///< sum of both lines' residuals
  int split = -1;  ///< last reading of the first line; -1 if no split qualifies
};

/// The smallest two-line residual over the splits of [first, last] that leave each part at
/// least 3 readings, and the leftmost split reaching it: the same answer as trying all of them.
/// With `below` finite only splits under it count, and with `first_below` the search stops at
/// the first one found (enough for a model test; then `split` need not be the best). A left
/// line's residual never falls as its part grows and a right one's never rises, so no split in
/// [a, b] beats left(a) + right(b): branch and bound on that bound visits O(log n) splits at a
/// sharp corner and a small share of them on an arc, each O(1) from the scan's prefix sums.
TwoLineSplit bestTwoLineSplit(const Scan& scan, int first, int last,
                              double below = std::numeric_limits<double>::infinity(),
                              bool first_below = false);

}  // namespace scanfeat
