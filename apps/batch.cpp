// SPDX-License-Identifier: BSD-3-Clause
#include "batch.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

namespace scanfeat {
namespace app {

namespace {

// A fixed pool that runs one chunk at a time; items are taken with an atomic counter so that
// slow scans do not hold a thread's share back.
class Pool {
 public:
  Pool(int threads, const std::function<void(int, BatchItem&)>& fn) : fn_(fn) {
    for (int t = 0; t < threads; ++t) threads_.emplace_back([this, t] { loop(t); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> l(m_);
      quit_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void start(std::vector<BatchItem>* items, std::size_t n) {
    {
      std::lock_guard<std::mutex> l(m_);
      items_ = items;
      n_ = n;
      next_ = 0;
      finished_ = 0;
      ++generation_;
    }
    cv_.notify_all();
  }
  /// Process items of the current chunk on the calling thread (as worker `t`) until none is
  /// left, then wait for the pool: the reader thread works too instead of idling.
  void helpAndWait(int t) {
    std::vector<BatchItem>* items;
    std::size_t n;
    {
      std::lock_guard<std::mutex> l(m_);
      items = items_;
      n = n_;
    }
    if (items)
      for (std::size_t i; (i = next_.fetch_add(1)) < n;) fn_(t, (*items)[i]);
    wait();
  }
  void wait() {
    std::unique_lock<std::mutex> l(m_);
    // Every worker must have left the chunk, not just finished its items: a late worker
    // would otherwise take items of the next chunk with this chunk's size.
    done_cv_.wait(l, [this] { return finished_ == threads_.size(); });
    items_ = nullptr;
  }

 private:
  void loop(int t) {
    unsigned seen = 0;
    for (;;) {
      std::vector<BatchItem>* items;
      std::size_t n;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [&] { return quit_ || generation_ != seen; });
        if (quit_) return;
        seen = generation_;
        items = items_;
        n = n_;
      }
      for (std::size_t i; (i = next_.fetch_add(1)) < n;) fn_(t, (*items)[i]);
      std::lock_guard<std::mutex> l(m_);
      if (++finished_ == threads_.size()) done_cv_.notify_all();
    }
  }
  std::function<void(int, BatchItem&)> fn_;
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  std::vector<BatchItem>* items_ = nullptr;
  std::size_t n_ = 0, finished_ = 0;
  std::atomic<std::size_t> next_{0};
  unsigned generation_ = 0;
  bool quit_ = false;
};

// Thrown from the reader's callback to stop reading when the run is asked to stop.
struct StopReading {};

// Move a scan as read into a batch item (its buffers swapped, io::takeScan).
void takeInput(BatchItem& it, io::ScanInput& in, std::size_t file) {
  io::takeScan(in, it.in);
  it.file = file;
  it.status = Status::success();
  it.read_error = false;
  it.text.clear();
  it.twist.reset();
}

}  // namespace

// Scan data (raw lines, ranges, clouds) read ahead of the workers before they get it. A scan
// costs about 200 bytes a beam while it is processed, 25-35 times its text or ranges, so this
// also bounds what the workers hold at once: a chunk of 4 MB of scan data is at most ~700 000
// beams in flight, and a larger scan is a chunk of its own.
constexpr std::size_t kChunkBytes = 4u << 20;
// Buffers of at most this size are kept for the next scan; larger ones are given back.
constexpr std::size_t kKeepBytes = 1u << 20;

int runBatch(const std::vector<std::string>& files, const io::ReadOptions& read,
             const BatchOptions& o, const std::function<void(int, BatchItem&)>& work,
             const std::function<void(BatchItem&)>& emit, Progress* progress) {
  const PreprocessParams* pre = o.preprocess;
  const bool deskew = pre && pre->deskew;
  // Deferred parsing moves the text parsing onto the pool; odometry-based de-skew needs the
  // previous scan's pose, so it keeps parsing in order here.
  io::ReadOptions ro = read;
  ro.defer_parsing = !(deskew && pre->motion != PreprocessParams::Motion::velocity);
  if (o.stop) ro.stop = o.stop;
  const int threads = std::max(1, o.threads);
  const std::size_t chunk = std::max<std::size_t>(1, o.chunk);

  // Parse (if deferred) and work; a parse failure is kept in the item for the in-order report.
  auto run = [&](int t, BatchItem& it) {
    if (!it.in.raw.empty()) {
      it.status = io::completeScan(it.in, ro);
      // A huge line is not needed once parsed: give it back before the scan is processed.
      if (it.in.raw.capacity() > kKeepBytes) std::string().swap(it.in.raw);
      if (!it.status.ok()) {
        it.read_error = true;
        return;
      }
      if (deskew) it.twist = velocityTwist(it.in.record);
    }
    work(t, it);
  };
  // threads - 1 pool threads; the calling thread, between reading chunks, is the last worker.
  std::unique_ptr<Pool> pool;
  if (threads > 1) pool = std::make_unique<Pool>(threads - 1, run);

  int problems = 0;
  long scans = 0;
  std::vector<bool> stopped(files.size(), false);
  std::vector<BatchItem> filling(chunk), busy(chunk);
  std::size_t n_fill = 0, n_busy = 0, fill_bytes = 0;
  bool busy_running = false;
  MotionTracker motion;

  auto flush = [&](std::vector<BatchItem>& items, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      BatchItem& it = items[i];
      if (stopped[it.file]) continue;
      if (it.read_error) {
        reportError(it.in.position(), it.status.message);
        ++problems;
        if (!o.keep_going) {
          reportError(it.in.path, "stopped at the first bad scan (--keep-going reads on)");
          stopped[it.file] = true;
        }
        continue;
      }
      emit(it);
      ++scans;
    }
  };
  // Hand the filled chunk to the pool (or run it here). The finished chunk is written after
  // the next one has started, so that the pool never waits for the output.
  std::vector<BatchItem> finished(pool ? chunk : 0);
  auto dispatch = [&]() {
    if (!pool) {
      for (std::size_t i = 0; i < n_fill; ++i) run(0, filling[i]);
      flush(filling, n_fill);
      n_fill = 0;
      return;
    }
    std::size_t n_finished = 0;
    if (busy_running) {
      pool->helpAndWait(threads - 1);
      std::swap(busy, finished);
      n_finished = n_busy;
    }
    std::swap(filling, busy);
    n_busy = n_fill;
    n_fill = 0;
    pool->start(&busy, n_busy);
    busy_running = true;
    flush(finished, n_finished);
  };

  // Wait for the chunk on the pool and write it.
  auto drain = [&]() {
    if (!pool || !busy_running) return;
    pool->helpAndWait(threads - 1);
    busy_running = false;
    flush(busy, n_busy);
    n_busy = 0;
  };

  for (std::size_t fi = 0; fi < files.size(); ++fi) {
    if (o.stop && o.stop()) break;
    const std::string& f = files[fi];
    if (progress) progress->fileStarted(fi);
    bool read_stopped = false;
    Status s;
    try {
      s = io::readScans(
          f, ro,
          [&](io::ScanInput& in) {
            if (o.stop && (n_fill & 63) == 0 && o.stop()) throw StopReading{};
            BatchItem& it = filling[n_fill];
            takeInput(it, in, fi);
            if (deskew && it.in.raw.empty()) it.twist = inputTwist(motion, it.in, *pre);
            // A chunk ends at `chunk` scans or at kChunkBytes of scan data, whichever comes first,
            // so that memory is bounded by the batch, not by the size of the input's scans.
            fill_bytes += it.in.raw.size() + 8 * it.in.record.ranges.size() +
                          (it.in.cloud ? sizeof(PointLaser) * it.in.cloud->size() : 0);
            if (++n_fill == chunk || fill_bytes >= kChunkBytes) {
              const bool large = fill_bytes >= kChunkBytes;
              dispatch();
              fill_bytes = 0;
              // No read-ahead beside a chunk this large: its scans are processed first.
              if (large) drain();
            }
            if (progress) progress->update(scans, it.in.record.offset);
          },
          [&](const std::string& pos, const std::string& why) {
            reportError(pos, why);
            ++problems;
            if (!o.keep_going) {
              reportError(f, "stopped at the first bad scan (--keep-going reads on)");
              read_stopped = true;
            }
            return o.keep_going;
          });
    } catch (const StopReading&) {
      break;
    }
    if (!s.ok() && !read_stopped) {
      reportError(f, s.message);
      ++problems;
    }
  }
  dispatch();
  drain();
  if (progress) {
    progress->update(scans, 0);
    progress->finish();
  }
  return problems;
}

}  // namespace app
}  // namespace scanfeat
