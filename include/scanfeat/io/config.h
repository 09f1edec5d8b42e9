// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file config.h
/// YAML configuration of the landmark pipeline (keys in docs/configuration.md).
#include <string>

#include "scanfeat/landmarks/landmark_params.h"

namespace scanfeat {
namespace io {

/// Overlay the values in a YAML file onto params. Unknown keys, wrong types and values that
/// fail validation are errors naming the key.
/// Largest configuration file read (a configuration is a few KB).
constexpr std::size_t kMaxConfigBytes = 1u << 20;
/// Reads a configuration file: a regular file of at most kMaxConfigBytes.
Status loadParamsYaml(const std::string& path, LandmarkParams& params);
/// Same from YAML text.
Status parseParamsYaml(const std::string& text, LandmarkParams& params);
/// The parameters as YAML (every key, with its current value).
std::string paramsToYaml(const LandmarkParams& params);

}  // namespace io
}  // namespace scanfeat
