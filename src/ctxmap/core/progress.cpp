#include "ctxmap/core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <iostream>

namespace ctxmap::core {

bool Progress::stderr_is_tty() {
  return ::isatty(STDERR_FILENO) == 1;
}

Progress::Progress(std::string label, std::size_t total, std::string unit)
    : Progress(std::move(label), total, std::move(unit), std::cerr, stderr_is_tty()) {}

Progress::Progress(std::string label, std::size_t total, std::string unit, std::ostream& out,
                   bool enabled)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      out_(out),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  // A loop that threw leaves its line unfinished; end it so the error prints on a line of its own.
  if (enabled_ && !finished_ && done_ > 0) out_ << '\n' << std::flush;
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::tick(std::size_t n) {
  done_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(false);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(true);
}

void Progress::draw(bool final_line) {
  const std::size_t done = done_.load();
  const double t = elapsed_s();
  const double rate = t > 0 ? done / t : 0.0;
  std::string line = fmt::format("{}  {}/{} {}  {:.1f}/s", label_, done, total_, unit_, rate);
  if (final_line) {
    line += fmt::format("  {:.1f}s", t);
  } else if (rate > 0 && total_ > done) {
    line += fmt::format("  ETA {:.0f}s", (total_ - done) / rate);
  }
  // \33[K clears what a longer previous line left behind.
  out_ << '\r' << line << "\33[K" << (final_line ? "\n" : "") << std::flush;
}

}  // namespace ctxmap::core
