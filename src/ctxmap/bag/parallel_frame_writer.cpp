#include "ctxmap/bag/parallel_frame_writer.hpp"

#include <algorithm>

namespace ctxmap::bag {

ParallelFrameWriter::ParallelFrameWriter(io::RecordingWriter& writer, int threads)
    : writer_(writer) {
  const int n =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  capacity_ = 2 * static_cast<std::size_t>(n);
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { work(); });
}

ParallelFrameWriter::~ParallelFrameWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  changed_.notify_all();
  for (auto& t : threads_) t.join();
}

void ParallelFrameWriter::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void ParallelFrameWriter::push(int index, io::FrameData frame) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < capacity_ || error_; });
  rethrow_locked();
  queue_.emplace_back(index, std::move(frame));
  lock.unlock();
  changed_.notify_all();
}

void ParallelFrameWriter::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || error_; });
  rethrow_locked();
}

void ParallelFrameWriter::work() {
  for (;;) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    auto job = std::move(queue_.front());
    queue_.pop_front();
    ++busy_;
    lock.unlock();
    changed_.notify_all();
    std::exception_ptr error;
    try {
      writer_.write_frame(job.first, job.second);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    --busy_;
    if (error && !error_) error_ = error;
    lock.unlock();
    changed_.notify_all();
  }
}

}  // namespace ctxmap::bag
