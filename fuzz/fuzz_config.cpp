// SPDX-License-Identifier: BSD-3-Clause
// YAML configuration: any text is accepted or rejected with a message; accepted parameters
// print back to YAML that parses to the same printout.
#include "fuzz_common.h"
#include "scanfeat/io/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scanfeat;
  const std::string text(reinterpret_cast<const char*>(data), size);
  LandmarkParams p;
  const Status s = io::parseParamsYaml(text, p);
  if (!s.ok()) {
    if (s.message.empty()) __builtin_trap();  // every rejection says why
    return 0;
  }
  if (!p.validate().ok()) __builtin_trap();  // accepted means valid
  const std::string yaml = io::paramsToYaml(p);
  LandmarkParams q;
  if (!io::parseParamsYaml(yaml, q).ok() || io::paramsToYaml(q) != yaml) __builtin_trap();
  return 0;
}
