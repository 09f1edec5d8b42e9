// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Decompression of bag chunks into a buffer of the size the container declares (ROS 1 chunks:
// bz2, lz4 frames; MCAP chunks: lz4 frames, zstd frames).
#include <cstddef>

#include "scanfeat/status.h"

namespace scanfeat {
namespace io {

/// An LZ4 frame (the format of ROS 1 `lz4` and MCAP `lz4` chunks) into out[0, capacity);
/// `got` is the decompressed size. An error if the frame is corrupt, cut short, or larger.
Status decompressLz4Frame(const char* data, std::size_t n, char* out, std::size_t capacity,
                          std::size_t& got);
/// A zstd frame (MCAP `zstd` chunks), likewise.
Status decompressZstd(const char* data, std::size_t n, char* out, std::size_t capacity,
                      std::size_t& got);

}  // namespace io
}  // namespace scanfeat
