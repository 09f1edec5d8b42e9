// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file status.h
/// Result codes: data problems are values, not exceptions.
#include <string>

namespace scanfeat {

enum class StatusCode {
  ok = 0,
  too_few_points,  ///< fewer readings than the method needs
  degenerate,      ///< geometry does not define the model (collinear points, parallel lines, ...)
  not_converged,   ///< an iterative fit stopped without converging
  rejected,        ///< fitted, but failed an acceptance test
  invalid_input,   ///< the input scan itself is unusable (empty, all NaN, bad bearings, ...)
  invalid_parameter,  ///< a parameter is out of its allowed range
  io_error            ///< a file could not be read or parsed
};

/// Human-readable name of a status code ("ok", "too_few_points", ...).
const char* toString(StatusCode code);

struct Status {
  StatusCode code = StatusCode::ok;
  std::string message;

  static Status success() { return {}; }
  static Status error(StatusCode c, std::string msg) { return {c, std::move(msg)}; }
  bool ok() const { return code == StatusCode::ok; }
  explicit operator bool() const { return ok(); }
};

}  // namespace scanfeat
