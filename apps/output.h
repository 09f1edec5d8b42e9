// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Output of the scanfeat commands: whole lines, written by a thread of their own so that the
// kernel's copying overlaps the extraction; errors (a full disk, a closed pipe) are reported
// once, naming the output.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "scanfeat/status.h"

namespace scanfeat {
namespace app {

/// Outputs never overwrite inputs: the inputs' identities (device and inode, so that a symlink
/// or a hard link to an input counts as the input) are remembered when they are expanded, and
/// every output is checked against them before it is opened.
void rememberInputs(const std::vector<std::string>& files);
/// An error naming `path` when it is, or resolves to, one of the remembered inputs.
Status refuseInput(const std::string& path);

/// A file that replaces its destination only once it is complete: it is written to a temporary
/// file in the destination's directory and renamed over it by commit(), so that a failed or
/// interrupted write leaves the old file as it was. Devices and pipes (/dev/null, a FIFO) are
/// written directly. A symlink is followed: its target is replaced, the link stays.
class ReplacingFile {
 public:
  ReplacingFile() = default;
  ~ReplacingFile();
  ReplacingFile(const ReplacingFile&) = delete;
  ReplacingFile& operator=(const ReplacingFile&) = delete;
  /// Refuses an input (refuseInput) and creates the temporary file; its descriptor is fd().
  Status begin(const std::string& path);
  /// Where to write: the temporary file, or the destination itself for a device or a pipe.
  const std::string& writePath() const { return write_path_; }
  int fd() const { return fd_; }
  /// Closes the descriptor and puts the file in place.
  Status commit();
  /// Closes and removes the temporary file (also done by the destructor if not committed).
  void discard();

 private:
  std::string dest_, write_path_;
  int fd_ = -1;
  bool temporary_ = false;
};

/// Writes `path` through `write(where)` (for writers that take a file name, as VTK's) and puts
/// it in place only when that succeeds.
Status writeReplacing(const std::string& path,
                      const std::function<Status(const std::string& where)>& write);

/// Replaces `path` (as ReplacingFile) with `text`.
Status replaceFileWith(const std::string& path, const std::string& text);

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Open `path` for writing (empty: standard output), through a ReplacingFile: the path is
  /// refused when it names an input, and replaced only by a complete output. Reports and
  /// returns false on failure.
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
  ReplacingFile file_;  // unused for standard output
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
