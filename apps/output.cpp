#include "output.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common.h"

namespace scanfeat {
namespace app {

namespace {
constexpr std::size_t kBlock = 1 << 20;  // bytes handed to the writer at a time
constexpr std::size_t kQueued = 8;       // blocks that may wait (bounds the memory)
}  // namespace

OutputFile::~OutputFile() { close(); }

bool OutputFile::open(const std::string& path) {
  name_ = path.empty() ? "<stdout>" : path;
  if (path.empty()) {
    fd_ = STDOUT_FILENO;
  } else {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      reportError(path, std::string("cannot open for writing: ") + std::strerror(errno));
      return false;
    }
    own_fd_ = true;
  }
  current_.reserve(kBlock + 65536);
  writer_ = std::thread([this] { run(); });
  return true;
}

void OutputFile::write(const std::string& text) {
  if (fd_ < 0) return;
  current_ += text;
  if (current_.size() >= kBlock) handOver(false);
}

void OutputFile::handOver(bool) {
  std::unique_lock<std::mutex> l(m_);
  space_.wait(l, [this] { return queue_.size() < kQueued || failed_; });
  if (failed_) {
    current_.clear();
    return;
  }
  queue_.push_back(std::move(current_));
  // Reuse a written block: fresh megabyte buffers would each cost page faults.
  if (!free_.empty()) {
    current_ = std::move(free_.front());
    free_.pop_front();
  } else {
    current_ = std::string();
  }
  current_.clear();
  current_.reserve(kBlock + 65536);
  cv_.notify_one();
}

void OutputFile::run() {
  for (;;) {
    std::string block;
    {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;
      block = std::move(queue_.front());
      queue_.pop_front();
      space_.notify_one();
    }
    std::size_t done = 0;
    while (done < block.size()) {
      const ssize_t n = ::write(fd_, block.data() + done, block.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        std::lock_guard<std::mutex> l(m_);
        failed_ = true;
        error_ = n < 0 ? errno : EIO;
        queue_.clear();
        space_.notify_all();
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    std::lock_guard<std::mutex> l(m_);
    if (free_.size() < kQueued) free_.push_back(std::move(block));
  }
}

bool OutputFile::failed() const {
  std::lock_guard<std::mutex> l(m_);
  return failed_;
}

bool OutputFile::close() {
  if (fd_ < 0) return !failed_;
  if (!current_.empty()) handOver(true);
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  bool ok = !failed_;
  if (own_fd_ && ::close(fd_) != 0 && ok) {
    ok = false;
    error_ = errno;
    failed_ = true;
  }
  fd_ = -1;
  if (!ok && !reported_) {
    reported_ = true;
    reportError(name_, error_ == EPIPE ? std::string("output closed by its reader (broken pipe); stopped")
                                       : std::string("write failed: ") + std::strerror(error_));
  }
  return ok;
}

}  // namespace app
}  // namespace scanfeat
