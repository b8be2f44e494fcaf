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

QueryOutcome query_with_retries(const VlmBackend& backend, const VlmRequest& request,
                                const RetryConfig& config, std::uint64_t jitter_seed,
                                const SleepFn& sleep) {
  if (config.max_attempts < 1) throw core::Error("retry: max_attempts must be at least 1");
  if (!(config.initial_backoff_s >= 0) || !(config.max_backoff_s >= 0))
    throw core::Error("retry: backoff must not be negative");
  if (!(config.jitter >= 0 && config.jitter < 1))
    throw core::Error("retry: jitter must be in [0, 1)");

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
    const VlmAttempt a = backend.attempt(request);
    ++outcome.attempts;
    outcome.last_http_status = a.http_status;
    if (a.reply) {
      outcome.reply = a.reply;
      outcome.error.clear();
      break;
    }
    outcome.error = a.error.empty() ? "attempt failed without an error message" : a.error;
    if (!a.retryable || i + 1 == config.max_attempts) break;
    double delay = backoff_delay_s(config, i) * spread(rng);
    if (a.retry_after_s)
      delay = std::max(delay, std::clamp(*a.retry_after_s, 0.0, kMaxRetryAfterS));
    do_sleep(delay);
  }
  outcome.latency_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!outcome.reply && outcome.attempts > 1)
    outcome.error = "after " + std::to_string(outcome.attempts) + " attempts: " + outcome.error;
  return outcome;
}

}  // namespace ctxmap::reasoning
