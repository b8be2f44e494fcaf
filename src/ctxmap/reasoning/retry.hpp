#pragma once
// Retries of one VLM query: exponential backoff with jitter on what the backend calls retryable,
// honouring the server's Retry-After up to max_backoff_s (a server's word must not stall a run
// for as long as it says).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/reasoning/request_gate.hpp"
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
  v.field("max_attempts", c.max_attempts, "attempts per query, the first included",
          core::at_least(1));
  v.field("initial_backoff_s", c.initial_backoff_s,
          "delay before the first retry [s]; doubles with each further retry", core::at_least(0));
  v.field("max_backoff_s", c.max_backoff_s,
          "upper bound of every delay between attempts [s], a server's Retry-After included",
          core::at_least(0));
  v.rule("max_backoff_s", c.max_backoff_s >= c.initial_backoff_s,
         "must be at least initial_backoff_s");
  v.field("jitter", c.jitter,
          "relative random spread of each delay, so parallel queries do not retry in lockstep",
          core::in_range(0.0, 1.0));
}

struct QueryOutcome {
  std::optional<VlmReply> reply;  // set when an attempt succeeded
  int attempts = 0;
  double latency_s = 0.0;  // wall time over all attempts and the waits between them
  std::string error;       // the last attempt's error, or the gate's refusal; empty on success
  int last_http_status = 0;
  bool refused = false;  // the gate stopped the query (deadline, fail-fast)
};

using SleepFn = std::function<void(double seconds)>;

// The delay before retry number `retry` (0 for the first retry), before jitter.
double backoff_delay_s(const RetryConfig& config, int retry);

// The wait before that retry: the jittered backoff, or the server's Retry-After when longer, and
// never more than max_backoff_s.
double retry_delay_s(const RetryConfig& config, int retry, double jitter_factor,
                     std::optional<double> retry_after_s);

// Throws core::Error for a config out of range (the bounds of visit_fields). `sleep` defaults to
// std::this_thread::sleep_for; tests inject one that records. With a gate, every attempt passes
// it (an attempt's timeout and each wait end at the gate's deadline) and a refusal ends the query.
QueryOutcome query_with_retries(const VlmBackend& backend, const VlmRequest& request,
                                const RetryConfig& config, std::uint64_t jitter_seed,
                                const SleepFn& sleep = {}, RequestGate* gate = nullptr);

}  // namespace ctxmap::reasoning
