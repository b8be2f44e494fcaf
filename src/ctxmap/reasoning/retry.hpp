#pragma once
// Retries of one VLM query: exponential backoff with jitter on what the backend calls retryable,
// never sooner than the server's Retry-After.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct RetryConfig {
  int max_attempts = 4;
  double initial_backoff_s = 0.5;
  double max_backoff_s = 8.0;
  double jitter = 0.25;  // each delay is scaled by a uniform factor in [1 - jitter, 1 + jitter]
};

template <class V>
void visit_fields(V& v, RetryConfig& c) {
  v.field("max_attempts", c.max_attempts, "attempts per query, the first included (>= 1)");
  v.field("initial_backoff_s", c.initial_backoff_s,
          "delay before the first retry [s]; doubles with each further retry");
  v.field("max_backoff_s", c.max_backoff_s, "upper bound of the doubling delay [s]");
  v.field("jitter", c.jitter,
          "relative random spread of each delay, in [0, 1), so parallel queries do not retry in "
          "lockstep");
}

// A server's Retry-After beyond this is not waited for in full: a minute is already long for one
// object, and the query fails over to the next attempt after it.
inline constexpr double kMaxRetryAfterS = 60.0;

struct QueryOutcome {
  std::optional<VlmReply> reply;  // set when an attempt succeeded
  int attempts = 0;
  double latency_s = 0.0;  // wall time over all attempts and the waits between them
  std::string error;       // the last attempt's error; empty on success
  int last_http_status = 0;
};

using SleepFn = std::function<void(double seconds)>;

// The delay before retry number `retry` (0 for the first retry), before jitter.
double backoff_delay_s(const RetryConfig& config, int retry);

// Throws core::Error for a config out of range (max_attempts < 1, negative backoff, jitter outside
// [0, 1)). `sleep` defaults to std::this_thread::sleep_for; tests inject one that records.
QueryOutcome query_with_retries(const VlmBackend& backend, const VlmRequest& request,
                                const RetryConfig& config, std::uint64_t jitter_seed,
                                const SleepFn& sleep = {});

}  // namespace ctxmap::reasoning
