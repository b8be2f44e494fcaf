#pragma once
// Assembles frames from a stream in bag order: each scan of the primary laser opens a frame at its
// header stamp; every other sensor's message (other lasers, the image, ground-truth masks and
// beam ids) joins the nearest frame within that sensor's tolerance, one message per sensor and
// frame (the nearest wins). A frame is handed out as soon as the primary laser's clock has moved
// `window` past it, so only the frames and messages of that window are held, whatever the bag's
// length.
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace ctxmap::bag {

struct SyncCounts {
  std::uint64_t matched = 0;     // attached to a frame
  std::uint64_t unmatched = 0;   // no frame within the tolerance
  std::uint64_t late = 0;        // arrived after the frame it belongs to was written
  std::uint64_t superseded = 0;  // another message of the sensor was nearer to the same frame
};

// Half the median period of a sensor's header stamps (in bag order): nearer to a frame than that,
// a message is nearer to it than to its neighbours. The median, not the mean, so that a gap or a
// clock jump does not widen it. 0 when it cannot be told (under two increasing stamps).
std::int64_t half_median_period_ns(const std::vector<std::int64_t>& stamps_ns);

template <class Item>
class FrameSync {
 public:
  struct Frame {
    std::int64_t stamp_ns = 0;
    Item primary;
    std::vector<std::optional<Item>> items;  // one per sensor
  };
  using Emit = std::function<void(Frame&&)>;

  FrameSync(std::vector<std::int64_t> tolerance_ns, std::int64_t window_ns, Emit emit)
      : tolerance_(std::move(tolerance_ns)),
        window_(window_ns),
        emit_(std::move(emit)),
        counts_(tolerance_.size()) {}

  // A primary scan. False (and counted) when its stamp does not increase: a clock jump backwards
  // would match sensors and odometry to the wrong time, so such scans are dropped.
  bool add_frame(std::int64_t stamp_ns, Item primary) {
    if (have_frame_ && stamp_ns <= newest_) {
      ++backwards_;
      return false;
    }
    have_frame_ = true;
    newest_ = stamp_ns;
    Frame f;
    f.stamp_ns = stamp_ns;
    f.primary = std::move(primary);
    f.items.resize(tolerance_.size());
    frames_.push_back(std::move(f));
    while (!frames_.empty() && frames_.front().stamp_ns + window_ < newest_) emit_front();
    return true;
  }

  void add(std::size_t sensor, std::int64_t stamp_ns, Item item) {
    if (emitted_any_ && stamp_ns <= last_emitted_ + tolerance_[sensor] &&
        (frames_.empty() || nearer_first(stamp_ns, last_emitted_, frames_.front().stamp_ns))) {
      // Its frame is written already (or it is older than every frame still open).
      if (stamp_ns >= last_emitted_ - tolerance_[sensor])
        ++counts_[sensor].late;
      else
        ++counts_[sensor].unmatched;
      return;
    }
    pending_.push_back({sensor, stamp_ns, std::move(item)});
    // A sensor whose clock runs far ahead of the primary laser would otherwise pile up.
    if (pending_.size() > kMaxPending) {
      ++counts_[pending_.front().sensor].unmatched;
      pending_.pop_front();
    }
  }

  void finish() {
    while (!frames_.empty()) emit_front();
    for (const auto& p : pending_) ++counts_[p.sensor].unmatched;
    pending_.clear();
  }

  const SyncCounts& counts(std::size_t sensor) const { return counts_[sensor]; }
  std::uint64_t backwards() const { return backwards_; }

 private:
  static constexpr std::size_t kMaxPending = 256;
  struct Pending {
    std::size_t sensor;
    std::int64_t stamp_ns;
    Item item;
  };

  static std::int64_t distance(std::int64_t a, std::int64_t b) { return a > b ? a - b : b - a; }
  // True when t is at least as near to a as to b.
  static bool nearer_first(std::int64_t t, std::int64_t a, std::int64_t b) {
    return distance(t, a) <= distance(t, b);
  }

  void emit_front() {
    Frame f = std::move(frames_.front());
    frames_.pop_front();
    const bool has_next = !frames_.empty();
    const std::int64_t next = has_next ? frames_.front().stamp_ns : 0;
    std::vector<std::int64_t> best(tolerance_.size(), std::numeric_limits<std::int64_t>::max());
    std::deque<Pending> keep;
    for (auto& p : pending_) {
      if (has_next && !nearer_first(p.stamp_ns, f.stamp_ns, next)) {
        keep.push_back(std::move(p));
        continue;
      }
      const std::int64_t d = distance(p.stamp_ns, f.stamp_ns);
      SyncCounts& c = counts_[p.sensor];
      if (d > tolerance_[p.sensor]) {
        // Past the frame but not yet near enough to the next: wait for the next frame.
        if (p.stamp_ns > f.stamp_ns && !has_next)
          keep.push_back(std::move(p));
        else
          ++c.unmatched;
        continue;
      }
      if (f.items[p.sensor]) {
        ++c.superseded;
        if (d >= best[p.sensor]) continue;
      } else {
        ++c.matched;
      }
      best[p.sensor] = d;
      f.items[p.sensor] = std::move(p.item);
    }
    pending_ = std::move(keep);
    emitted_any_ = true;
    last_emitted_ = f.stamp_ns;
    emit_(std::move(f));
  }

  std::vector<std::int64_t> tolerance_;
  std::int64_t window_;
  Emit emit_;
  std::vector<SyncCounts> counts_;
  std::deque<Frame> frames_;
  std::deque<Pending> pending_;
  bool have_frame_ = false;
  std::int64_t newest_ = 0;
  bool emitted_any_ = false;
  std::int64_t last_emitted_ = 0;
  std::uint64_t backwards_ = 0;
};

}  // namespace ctxmap::bag
