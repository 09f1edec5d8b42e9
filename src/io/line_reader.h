// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reading text files line by line with a bound on the line length (internal to the readers):
// a corrupt or hostile file with a 100 MB line costs a bounded buffer, not 100 MB.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace scanfeat {
namespace io {

/// Longest text line the readers accept: a 10^6-beam CARMEN line is about 7 MB.
constexpr std::size_t kMaxLineBytes = 16u << 20;

class LineReader {
 public:
  /// `block`: bytes asked of the file at a time. The buffer is left uninitialised, so a small
  /// file touches only the pages it fills (zeroing 1 MB per file cost more than reading it).
  explicit LineReader(std::size_t max_line = kMaxLineBytes, std::size_t block = 1 << 20)
      : max_(max_line), cap_(block), buf_(new char[block]) {}
  ~LineReader() {
    if (f_) std::fclose(f_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool open(const std::string& path) {
    f_ = std::fopen(path.c_str(), "rb");
    return f_ != nullptr;
  }
  /// Read from an open stream (taken over: closed by the destructor) whose first bytes, `head`,
  /// were already read from it (they come first).
  void adopt(std::FILE* f, const std::string& head) {
    f_ = f;
    if (cap_ < head.size()) buf_.reset(new char[cap_ = head.size()]);
    std::memcpy(buf_.get(), head.data(), head.size());
    pos_ = 0;
    len_ = head.size();
  }
  /// The next line without its newline (and without a trailing '\r'); false at the end.
  /// A line longer than the bound is skipped to its end and returned empty with too_long set.
  bool next(std::string_view& line, bool& too_long) {
    too_long = false;
    carry_.clear();
    std::size_t line_bytes = 0;  // consumed for this line, newline excluded
    for (;;) {
      if (pos_ == len_) {
        if (eof_ || !f_) break;
        // Asked once a block (1 MB by default): an endless or slow input stops within one block.
        if (stop_ && *stop_ && (*stop_)()) {
          eof_ = stopped_ = true;
          break;
        }
        len_ = std::fread(buf_.get(), 1, cap_, f_);
        pos_ = 0;
        if (len_ == 0) {
          eof_ = true;
          // A read cut by a signal (EINTR) is the stop the signal asked for, not an error.
          if (std::ferror(f_))
            (errno == EINTR && stop_ && *stop_ && (*stop_)() ? stopped_ : error_) = true;
          break;
        }
      }
      const char* b = buf_.get() + pos_;
      const char* nl = static_cast<const char*>(std::memchr(b, '\n', len_ - pos_));
      const std::size_t n = nl ? static_cast<std::size_t>(nl - b) : len_ - pos_;
      if (!too_long) {
        if (nl && carry_.empty() && n <= max_) {
          // The whole line is in the buffer: hand it out without copying.
          pos_ += n + 1;
          return finish(std::string_view(b, n), n + 1, line);
        }
        if (carry_.size() + n > max_) {
          too_long = true;
          std::string().swap(carry_);
        } else {
          carry_.append(b, n);
        }
      }
      line_bytes += n;
      pos_ += n;
      if (nl) {
        ++pos_;
        return finish(too_long ? std::string_view() : std::string_view(carry_), line_bytes + 1,
                      line);
      }
    }
    if (line_bytes == 0) return false;  // nothing after the last newline
    return finish(too_long ? std::string_view() : std::string_view(carry_), line_bytes, line);
  }
  int lineNumber() const { return lineno_; }
  long offset() const { return offset_; }  ///< byte offset of the current line
  bool error() const { return error_ && !stopped_; }
  /// True when reading ended because `stop` said so (setStop).
  bool stopped() const { return stopped_; }
  /// A predicate asked before each block is read; true ends the input there.
  void setStop(const std::function<bool()>* stop) { stop_ = stop; }

 private:
  bool finish(std::string_view s, std::size_t consumed, std::string_view& line) {
    ++lineno_;
    offset_ = next_;
    next_ += static_cast<long>(consumed);
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    line = s;
    return true;
  }
  std::FILE* f_ = nullptr;
  std::size_t max_;
  std::size_t cap_;
  std::unique_ptr<char[]> buf_;
  std::size_t pos_ = 0, len_ = 0;
  std::string carry_;
  bool eof_ = false, error_ = false, stopped_ = false;
  const std::function<bool()>* stop_ = nullptr;
  int lineno_ = 0;
  long offset_ = 0, next_ = 0;
};

}  // namespace io
}  // namespace scanfeat
