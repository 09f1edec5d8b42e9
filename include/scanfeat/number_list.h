// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file number_list.h
/// A fixed count of comma-separated numbers, as the command-line options that take a noise
/// model, a pose or a band give them ("0.01,0.001,0.01,0.001").
#include <string>

namespace scanfeat {

/// Parse exactly `count` finite numbers separated by commas (spaces around each allowed) into
/// `values`. False, with `values` unchanged, for any other text: fewer or more numbers, an
/// empty field, text after a number, or a number that is not finite.
bool parseNumberList(const std::string& text, int count, double* values);

}  // namespace scanfeat
