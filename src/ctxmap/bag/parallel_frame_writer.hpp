#pragma once
// Writes frames on worker threads (PNG encoding dominates an import of raw images) while the bag
// is still being read. The queue is bounded, so at most a few frames are held whatever the bag's
// length; the first error of a worker is rethrown by the next push() or by finish().
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "ctxmap/io/recording.hpp"

namespace ctxmap::bag {

class ParallelFrameWriter {
 public:
  // threads: 0 = the hardware's threads.
  ParallelFrameWriter(io::RecordingWriter& writer, int threads);
  ~ParallelFrameWriter();  // stops the workers (frames still queued are dropped)
  ParallelFrameWriter(const ParallelFrameWriter&) = delete;
  ParallelFrameWriter& operator=(const ParallelFrameWriter&) = delete;

  void push(int index, io::FrameData frame);  // blocks while the queue is full
  void finish();                              // waits for every frame; rethrows a worker's error

 private:
  void work();
  void rethrow_locked();

  io::RecordingWriter& writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<int, io::FrameData>> queue_;
  std::size_t capacity_ = 2;
  int busy_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace ctxmap::bag
