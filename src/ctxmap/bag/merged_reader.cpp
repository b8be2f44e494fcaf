#include "ctxmap/bag/merged_reader.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {

namespace {

// rosbag2 writes no decompressed size beside a message; no sensor message comes near this.
constexpr std::uint64_t kMaxMessageBytes = std::uint64_t{1} << 30;

struct Part {
  std::unique_ptr<BagReader> reader;
  std::vector<std::size_t> merged_topic;  // local topic index -> merged index
};

// A part chosen for one read(): its filter and how its messages map back.
struct Active {
  Part* part = nullptr;
  std::size_t index = 0;            // position in the part list (file order)
  std::vector<std::size_t> topics;  // local filter; empty = all
};

class MergedReader final : public BagReader {
 public:
  MergedReader(std::vector<std::unique_ptr<BagReader>> readers, MergeOptions options);

  const BagSummary& summary() const override { return summary_; }
  std::vector<std::string> warnings() const override {
    std::vector<std::string> out;
    for (const auto& p : parts_) {
      const auto w = p.reader->warnings();
      out.insert(out.end(), w.begin(), w.end());
    }
    return out;
  }
  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const MessageView&)>& visit) override;

 private:
  std::vector<Active> choose(const std::vector<std::size_t>& topics);
  bool sequential(const std::vector<Active>& active) const;
  bool deliver(const Active& a, const MessageView& local,
               const std::function<bool(const MessageView&)>& visit);
  void read_merged(const std::vector<Active>& active,
                   const std::function<bool(const MessageView&)>& visit);

  std::vector<Part> parts_;
  MergeOptions options_;
  BagSummary summary_;
  std::vector<std::uint8_t> buffer_;  // the decompressed payload of the message being visited
};

MergedReader::MergedReader(std::vector<std::unique_ptr<BagReader>> readers, MergeOptions options)
    : options_(options) {
  summary_.storage = options.storage;
  bool any = false;
  for (auto& r : readers) {
    Part part{std::move(r), {}};
    const BagSummary& s = part.reader->summary();
    summary_.files.insert(summary_.files.end(), s.files.begin(), s.files.end());
    summary_.indexed = summary_.indexed && s.indexed;
    summary_.warnings.insert(summary_.warnings.end(), s.warnings.begin(), s.warnings.end());
    for (const TopicInfo& t : s.topics) {
      const auto it = std::find_if(summary_.topics.begin(), summary_.topics.end(), [&](auto& m) {
        return m.name == t.name && m.type == t.type && m.message_encoding == t.message_encoding;
      });
      if (it == summary_.topics.end()) {
        part.merged_topic.push_back(summary_.topics.size());
        summary_.topics.push_back(t);
      } else {
        part.merged_topic.push_back(static_cast<std::size_t>(it - summary_.topics.begin()));
        it->message_count += t.message_count;
        it->bytes += t.bytes;
        if (it->schema.empty()) it->schema = t.schema, it->schema_encoding = t.schema_encoding;
      }
    }
    if (s.message_count > 0) {
      summary_.start_ns = any ? std::min(summary_.start_ns, s.start_ns) : s.start_ns;
      summary_.end_ns = any ? std::max(summary_.end_ns, s.end_ns) : s.end_ns;
      any = true;
    }
    summary_.message_count += s.message_count;
    parts_.push_back(std::move(part));
  }
}

std::vector<Active> MergedReader::choose(const std::vector<std::size_t>& topics) {
  for (const std::size_t t : topics) {
    if (t >= summary_.topics.size())
      throw core::Error("topic index " + std::to_string(t) + " out of range (the bag has " +
                        std::to_string(summary_.topics.size()) + " topics)");
  }
  std::vector<Active> active;
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    Active a{&parts_[i], i, {}};
    for (std::size_t local = 0; local < parts_[i].merged_topic.size(); ++local) {
      if (std::find(topics.begin(), topics.end(), parts_[i].merged_topic[local]) != topics.end())
        a.topics.push_back(local);
    }
    // An empty filter means every topic, so a part holding none of the wanted ones is left out.
    if (!topics.empty() && a.topics.empty()) continue;
    if (parts_[i].reader->summary().message_count == 0 && parts_[i].reader->summary().indexed)
      continue;
    active.push_back(std::move(a));
  }
  return active;
}

bool MergedReader::sequential(const std::vector<Active>& active) const {
  for (std::size_t i = 1; i < active.size(); ++i) {
    const BagSummary& prev = active[i - 1].part->reader->summary();
    const BagSummary& next = active[i].part->reader->summary();
    if (!prev.indexed || !next.indexed || prev.end_ns > next.start_ns) return false;
  }
  return true;
}

bool MergedReader::deliver(const Active& a, const MessageView& local,
                           const std::function<bool(const MessageView&)>& visit) {
  MessageView m = local;
  m.topic = a.part->merged_topic.at(local.topic);
  if (options_.zstd_messages) {
    try {
      buffer_ = zstd_decompress_unknown_size(local.data, kMaxMessageBytes);
    } catch (const core::Error& e) {
      const auto& files = a.part->reader->summary().files;
      throw core::Error("message at log time " + std::to_string(local.log_time_ns) + " on " +
                            summary_.topics[m.topic].name + ": " + e.message(),
                        {files.empty() ? "" : files.front().string(), 0, ""});
    }
    m.data = buffer_;
  }
  return visit(m);
}

void MergedReader::read(const std::vector<std::size_t>& topics,
                        const std::function<bool(const MessageView&)>& visit) {
  const std::vector<Active> active = choose(topics);
  if (!sequential(active)) return read_merged(active, visit);
  for (const Active& a : active) {
    bool stopped = false;
    a.part->reader->read(a.topics, [&](const MessageView& m) {
      stopped = !deliver(a, m, visit);
      return !stopped;
    });
    if (stopped) return;
  }
}

// One producer thread per part, each parked inside its reader's callback until the consumer
// (this thread) has visited the message it offers: the payload span stays valid without a copy.
void MergedReader::read_merged(const std::vector<Active>& active,
                               const std::function<bool(const MessageView&)>& visit) {
  struct Slot {
    std::optional<MessageView> pending;
    bool done = false;
    std::exception_ptr error;
  };
  std::vector<Slot> slots(active.size());
  std::mutex mu;
  std::condition_variable cv;
  bool stop = false;
  std::vector<std::thread> threads;
  const auto finish = [&] {
    {
      std::lock_guard lock(mu);
      stop = true;
    }
    cv.notify_all();
    for (auto& t : threads) t.join();
    threads.clear();
  };
  for (std::size_t i = 0; i < active.size(); ++i) {
    threads.emplace_back([&, i] {
      try {
        active[i].part->reader->read(active[i].topics, [&](const MessageView& m) {
          std::unique_lock lock(mu);
          if (stop) return false;
          slots[i].pending = m;
          cv.notify_all();
          cv.wait(lock, [&] { return stop || !slots[i].pending; });
          return !stop;
        });
      } catch (...) {
        std::lock_guard lock(mu);
        slots[i].error = std::current_exception();
      }
      std::lock_guard lock(mu);
      slots[i].done = true;
      slots[i].pending.reset();
      cv.notify_all();
    });
  }
  try {
    for (;;) {
      std::unique_lock lock(mu);
      cv.wait(lock, [&] {
        return std::all_of(slots.begin(), slots.end(), [](auto& s) { return s.done || s.pending; });
      });
      std::optional<std::size_t> best;
      for (std::size_t i = 0; i < slots.size(); ++i) {
        if (slots[i].error) std::rethrow_exception(slots[i].error);
        if (slots[i].pending &&
            (!best || slots[i].pending->log_time_ns < slots[*best].pending->log_time_ns))
          best = i;
      }
      if (!best) break;
      const MessageView m = *slots[*best].pending;
      lock.unlock();
      const bool more = deliver(active[*best], m, visit);
      lock.lock();
      slots[*best].pending.reset();
      cv.notify_all();
      if (!more) break;
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
}

}  // namespace

std::unique_ptr<BagReader> merge_readers(std::vector<std::unique_ptr<BagReader>> parts,
                                         MergeOptions options) {
  return std::make_unique<MergedReader>(std::move(parts), options);
}

}  // namespace ctxmap::bag
