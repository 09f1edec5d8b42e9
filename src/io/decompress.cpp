// SPDX-License-Identifier: BSD-3-Clause
#include "decompress.h"

#include <memory>
#include <string>

#include <lz4frame.h>
#include <zstd.h>

namespace scanfeat {
namespace io {

namespace {
Status bad(const std::string& why) { return Status::error(StatusCode::invalid_input, why); }
}  // namespace

Status decompressLz4Frame(const char* data, std::size_t n, char* out, std::size_t capacity,
                          std::size_t& got) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION)))
    return Status::error(StatusCode::io_error, "cannot start lz4 decompression");
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(
      raw, &LZ4F_freeDecompressionContext);
  std::size_t in_pos = 0;
  got = 0;
  while (true) {
    std::size_t dst = capacity - got, src = n - in_pos;
    const std::size_t hint =
        LZ4F_decompress(ctx.get(), out + got, &dst, data + in_pos, &src, nullptr);
    if (LZ4F_isError(hint)) return bad(std::string("is corrupt (") + LZ4F_getErrorName(hint) + ")");
    got += dst;
    in_pos += src;
    if (hint == 0) return Status::success();  // the frame is complete
    if (in_pos == n) return bad("is cut short (the lz4 frame does not end)");
    if (got == capacity && src == 0) return bad("decompresses to more than its size field");
  }
}

Status decompressZstd(const char* data, std::size_t n, char* out, std::size_t capacity,
                      std::size_t& got) {
  const std::size_t r = ZSTD_decompress(out, capacity, data, n);
  if (ZSTD_isError(r)) return bad(std::string("is corrupt (") + ZSTD_getErrorName(r) + ")");
  got = r;
  return Status::success();
}

}  // namespace io
}  // namespace scanfeat
