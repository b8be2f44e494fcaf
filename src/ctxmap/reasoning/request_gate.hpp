#pragma once
// What every request of one reasoning run must pass: the run's deadline, and a fail-fast breaker
// that stops sending once the endpoint has refused the key, or could not be reached, several times
// in a row. Without it a wrong key or a stopped server costs one request (and its retries) per
// object before the run ends, and says the same thing 46 times.
//
// While a streak of such failures is open, attempts go one at a time, so that the breaker trips
// after at most max(threads in flight, fail_fast_after) requests instead of threads more.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

// Seconds on a monotonic clock; tests inject one.
using ClockFn = std::function<double()>;

struct GateConfig {
  int fail_fast_after = 3;   // consecutive auth or connection failures that stop the run; >= 1
  double deadline_s = 3600;  // from the gate's construction; > 0
  std::string base_url;      // named in the connection message
  std::string api_key_env;   // named in the authentication message
  bool key_sent = true;      // whether requests carry a key at all
};

class RequestGate {
 public:
  explicit RequestGate(GateConfig config, ClockFn now = {});

  // Blocks while a failure streak has another attempt in flight. Returns the one line why no
  // attempt may start (tripped breaker, deadline passed), or nullopt and counts the attempt as in
  // flight: then `release` must follow.
  std::optional<std::string> acquire();
  void release(const VlmAttempt& attempt);
  // Ends an acquired attempt that gave no result (the backend threw): counts nothing.
  void abandon();
  // Non-blocking: why nothing may be sent any more, or nullopt.
  std::optional<std::string> refusal() const;
  double remaining_s() const;
  // The first refusal given, or empty: why objects of this run went unasked.
  std::string stop_reason() const;

 private:
  enum class Streak { kNone, kAuth, kConnection };
  std::optional<std::string> refusal_locked() const;

  GateConfig config_;
  ClockFn now_;
  double deadline_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Streak streak_ = Streak::kNone;
  int count_ = 0;
  int in_flight_ = 0;
  std::string tripped_;          // the breaker's line once it tripped
  mutable std::string refused_;  // the first refusal given
};

}  // namespace ctxmap::reasoning
