// SPDX-License-Identifier: BSD-3-Clause
#include "output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <utility>

#include "common.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {
constexpr std::size_t kBlock = 1 << 20;  // bytes handed to the writer at a time
constexpr std::size_t kQueued = 8;       // blocks that may wait (bounds the memory)

std::mutex g_inputs_mutex;
std::set<std::pair<dev_t, ino_t>> g_inputs;

Status ioError(const std::string& what) {
  return Status::error(StatusCode::io_error, what + ": " + std::strerror(errno));
}
}  // namespace

void rememberInputs(const std::vector<std::string>& files) {
  std::lock_guard<std::mutex> l(g_inputs_mutex);
  for (const auto& f : files) {
    struct stat st {};
    if (::stat(f.c_str(), &st) == 0) g_inputs.insert({st.st_dev, st.st_ino});
  }
}

Status refuseInput(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Status::success();  // not there: not an input
  std::lock_guard<std::mutex> l(g_inputs_mutex);
  if (g_inputs.count({st.st_dev, st.st_ino}))
    return Status::error(
        StatusCode::invalid_parameter,
        "is one of the inputs (or a link to one); refusing to overwrite it: choose another output");
  return Status::success();
}

ReplacingFile::~ReplacingFile() { discard(); }

Status ReplacingFile::begin(const std::string& path) {
  discard();
  Status s = refuseInput(path);
  if (!s.ok()) return s;
  dest_ = path;
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    // A device or a pipe cannot be replaced by a rename (and /dev/null must not be).
    if (S_ISDIR(st.st_mode)) return Status::error(StatusCode::io_error, "is a directory");
    write_path_ = path;
    temporary_ = false;
    fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) return ioError("cannot open for writing");
    return Status::success();
  }
  // A symlink's target is what gets replaced (the link itself stays).
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(fs::path(path), ec);
  if (!ec) dest_ = target.string();
  const fs::path dir = fs::path(dest_).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    return Status::error(StatusCode::io_error, "directory " + dir.string() + " does not exist");
  std::string tmpl = ((dir.empty() ? fs::path(".") : dir) /
                      ("." + fs::path(dest_).filename().string() + ".XXXXXX"))
                         .string();
  fd_ = ::mkostemp(tmpl.data(), O_CLOEXEC);
  if (fd_ < 0) return ioError("cannot open for writing");
  write_path_ = tmpl;
  temporary_ = true;
  // mkstemp makes the file private; an output gets the mode a new file would get (or keeps the
  // mode of the file it replaces).
  mode_t mode = 0;
  if (exists) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  ::fchmod(fd_, mode);
  return Status::success();
}

Status ReplacingFile::commit() {
  if (fd_ >= 0 && ::close(fd_) != 0) {
    fd_ = -1;
    Status s = ioError("write failed");
    discard();
    return s;
  }
  fd_ = -1;
  if (temporary_) {
    if (::rename(write_path_.c_str(), dest_.c_str()) != 0) {
      Status s = ioError("cannot put the output in place");
      discard();
      return s;
    }
    temporary_ = false;
  }
  return Status::success();
}

void ReplacingFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (temporary_) ::unlink(write_path_.c_str());
  temporary_ = false;
}

Status replaceFileWith(const std::string& path, const std::string& text) {
  ReplacingFile f;
  Status s = f.begin(path);
  if (!s.ok()) return s;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(f.fd(), text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      return n < 0 ? ioError("write failed") : Status::error(StatusCode::io_error, "write failed");
    done += static_cast<std::size_t>(n);
  }
  return f.commit();
}

Status writeReplacing(const std::string& path,
                      const std::function<Status(const std::string& where)>& write) {
  ReplacingFile f;
  Status s = f.begin(path);
  if (!s.ok()) return s;
  s = write(f.writePath());
  if (!s.ok()) return s;  // the destructor removes the temporary file
  return f.commit();
}

OutputFile::~OutputFile() { close(); }

bool OutputFile::open(const std::string& path) {
  name_ = path.empty() ? "<stdout>" : path;
  if (path.empty()) {
    fd_ = STDOUT_FILENO;
  } else {
    Status s = file_.begin(path);
    if (!s.ok()) {
      reportError(path, s.message);
      return false;
    }
    fd_ = file_.fd();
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
  fd_ = -1;
  if (own_fd_) {
    own_fd_ = false;
    if (!ok) {
      file_.discard();  // the destination keeps what it had
    } else {
      Status s = file_.commit();
      if (!s.ok()) {
        reported_ = true;
        failed_ = true;
        reportError(name_, s.message);
        return false;
      }
    }
  }
  if (!ok && !reported_) {
    reported_ = true;
    reportError(name_, error_ == EPIPE
                           ? std::string("output closed by its reader (broken pipe); stopped")
                           : std::string("write failed: ") + std::strerror(error_));
  }
  return ok;
}

}  // namespace app
}  // namespace scanfeat
