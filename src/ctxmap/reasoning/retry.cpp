#include "ctxmap/reasoning/retry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {

double backoff_delay_s(const RetryConfig& config, int retry) {
  return std::min(config.max_backoff_s, config.initial_backoff_s * std::ldexp(1.0, retry));
}

double retry_delay_s(const RetryConfig& config, int retry, double jitter_factor,
                     std::optional<double> retry_after_s) {
  double delay = backoff_delay_s(config, retry) * jitter_factor;
  if (retry_after_s) delay = std::max(delay, *retry_after_s);
  return std::clamp(delay, 0.0, config.max_backoff_s);
}

QueryOutcome query_with_retries(const VlmBackend& backend, const VlmRequest& request,
                                const RetryConfig& config, std::uint64_t jitter_seed,
                                const SleepFn& sleep, RequestGate* gate) {
  core::validate(config, "retry");
  const auto do_sleep = [&](double s) {
    if (sleep)
      sleep(s);
    else
      std::this_thread::sleep_for(std::chrono::duration<double>(s));
  };
  // Seeded per query, so a run's waits are reproducible yet parallel queries spread apart.
  std::mt19937_64 rng(jitter_seed);
  std::uniform_real_distribution<double> spread(1.0 - config.jitter, 1.0 + config.jitter);

  QueryOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < config.max_attempts; ++i) {
    VlmRequest r = request;
    if (gate) {
      if (auto no = gate->acquire()) {
        outcome.error = *no;
        outcome.refused = true;
        break;
      }
      // The last attempt before the deadline gets what is left of it (curl's floor is 1 ms).
      r.timeout_s = std::min(r.timeout_s, std::max(gate->remaining_s(), 0.001));
    }
    VlmAttempt a;
    try {
      a = backend.attempt(r);
    } catch (...) {
      if (gate) gate->abandon();  // a waiting thread must not wait for this attempt forever
      throw;
    }
    if (gate) gate->release(a);
    ++outcome.attempts;
    outcome.last_http_status = a.http_status;
    if (a.reply) {
      outcome.reply = a.reply;
      outcome.error.clear();
      break;
    }
    outcome.error = a.error.empty() ? "attempt failed without an error message" : a.error;
    if (!a.retryable || i + 1 == config.max_attempts) break;
    double delay = retry_delay_s(config, i, spread(rng), a.retry_after_s);
    if (gate) delay = std::min(delay, gate->remaining_s());
    do_sleep(delay);
  }
  outcome.latency_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!outcome.reply && !outcome.refused && outcome.attempts > 1)
    outcome.error = "after " + std::to_string(outcome.attempts) + " attempts: " + outcome.error;
  return outcome;
}

}  // namespace ctxmap::reasoning
