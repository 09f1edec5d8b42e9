// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/number_list.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace scanfeat {

bool parseNumberList(const std::string& text, int count, double* values) {
  if (count < 1) return false;
  std::vector<double> parsed;
  const char* p = text.c_str();
  for (int k = 0; k < count; ++k) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    // strtod skips leading spaces itself; a field that is empty or not a number leaves end at p.
    if (end == p || errno == ERANGE || !std::isfinite(v)) return false;
    p = end;
    while (std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (k + 1 < count) {
      if (*p != ',') return false;
      ++p;
    }
    parsed.push_back(v);
  }
  if (*p != '\0') return false;
  for (int k = 0; k < count; ++k) values[k] = parsed[static_cast<std::size_t>(k)];
  return true;
}

}  // namespace scanfeat
