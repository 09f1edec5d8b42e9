// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Batch processing of many scans: reading on the calling thread, the work on a pool of
// threads, results handed back in input order.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common.h"

namespace scanfeat {
namespace app {

struct BatchItem {
  io::ScanInput in;
  std::optional<Twist> twist;  ///< for de-skew, when the parameters ask for it
  std::size_t file = 0;        ///< index into the file list
  bool read_error = false;     ///< a deferred parse failed (status says why)
  // Filled by the work function:
  Status status;
  Landmarks landmarks;
  double time_us = 0.0;
  std::string text;  ///< output of this scan (complete lines)
  ScanView view;     ///< when rendering
};

struct BatchOptions {
  int threads = 1;
  bool keep_going = false;
  std::size_t chunk = 256;  ///< scans per hand-over between the reader and the pool
  const PreprocessParams* preprocess = nullptr;  ///< for the de-skew twist, if any
  /// Asked between chunks: true ends the run early (e.g. the output's reader went away).
  std::function<bool()> stop;
};

/// Read every scan of `files`, run `work(worker, item)` on each (worker in [0, threads)), and
/// call `emit(item)` in input order on the calling thread. Malformed scans are reported here
/// (a bad scan ends its file unless keep_going); `emit` sees only scans that were read.
/// Returns the number of reading problems.
int runBatch(const std::vector<std::string>& files, const io::ReadOptions& read,
             const BatchOptions& options, const std::function<void(int, BatchItem&)>& work,
             const std::function<void(BatchItem&)>& emit, Progress* progress = nullptr);

}  // namespace app
}  // namespace scanfeat
