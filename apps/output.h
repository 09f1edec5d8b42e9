#pragma once
// Output of the scanfeat commands: whole lines, written by a thread of their own so that the
// kernel's copying overlaps the extraction; errors (a full disk, a closed pipe) are reported
// once, naming the output.
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

namespace scanfeat {
namespace app {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Open `path` for writing (empty: standard output). Reports and returns false on failure.
  bool open(const std::string& path);
  /// Append text (complete lines); blocks only when several megabytes wait to be written.
  void write(const std::string& text);
  /// Write everything and stop the writer; false (reported) if a write failed.
  bool close();
  /// True once a write has failed (e.g. the reader of a pipe went away): callers may stop early.
  bool failed() const;
  const std::string& name() const { return name_; }

 private:
  void run();
  void handOver(bool force);
  int fd_ = -1;
  bool own_fd_ = false;
  std::string name_;
  std::string current_;
  std::deque<std::string> queue_, free_;  // blocks to write; written blocks for reuse
  mutable std::mutex m_;
  std::condition_variable cv_, space_;
  std::thread writer_;
  bool stop_ = false, failed_ = false, reported_ = false;
  int error_ = 0;
};

}  // namespace app
}  // namespace scanfeat
