#pragma once
// Progress of a long loop on a terminal: "label  120/300 frames  45.2/s  ETA 4s", redrawn in place
// at most 10 times a second. Silent when stderr is not a TTY, so logs and CI stay clean.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <ostream>
#include <string>

namespace ctxmap::core {

class Progress {
 public:
  // enabled: show output; by default only when stderr is a terminal.
  Progress(std::string label, std::size_t total, std::string unit = "frames");
  Progress(std::string label, std::size_t total, std::string unit, std::ostream& out, bool enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void tick(std::size_t n = 1);  // thread-safe
  void finish();                 // prints the final line (once)
  std::size_t done() const { return done_.load(); }
  double elapsed_s() const;

  static bool stderr_is_tty();

 private:
  void draw(bool final_line);

  std::string label_;
  std::size_t total_;
  std::string unit_;
  std::ostream& out_;
  bool enabled_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
  bool finished_ = false;
};

}  // namespace ctxmap::core
