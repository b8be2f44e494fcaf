// The retry policy against a scripted in-process backend: which failures are retried, how long it
// waits, and what the outcome reports. Sleeping is injected, so nothing here waits.

#include "ctxmap/reasoning/retry.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class ScriptedBackend : public VlmBackend {
 public:
  explicit ScriptedBackend(std::vector<VlmAttempt> script)
      : script_(script.begin(), script.end()) {}
  std::string name() const override { return "scripted"; }
  VlmAttempt attempt(const VlmRequest&) const override {
    std::lock_guard lock(mutex_);
    ++calls_;
    if (script_.empty()) return failure(500, true);
    VlmAttempt a = script_.front();
    script_.pop_front();
    return a;
  }
  int calls() const { return calls_; }

  static VlmAttempt success(const std::string& text = "ok") {
    VlmAttempt a;
    a.http_status = 200;
    a.reply = VlmReply{text, 10, 2};
    return a;
  }
  static VlmAttempt failure(int status, bool retryable, std::optional<double> retry_after = {}) {
    VlmAttempt a;
    a.http_status = status;
    a.retryable = retryable;
    a.retry_after_s = retry_after;
    a.error = "scripted: HTTP " + std::to_string(status);
    return a;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::deque<VlmAttempt> script_;
  mutable int calls_ = 0;
};

struct Recorder {
  std::vector<double> sleeps;
  SleepFn fn() {
    return [this](double s) { sleeps.push_back(s); };
  }
};

RetryConfig no_jitter() {
  RetryConfig c;
  c.jitter = 0.0;
  return c;
}

TEST(Retry, FirstSuccessNeedsOneAttempt) {
  ScriptedBackend b({ScriptedBackend::success("answer")});
  Recorder r;
  const QueryOutcome out = query_with_retries(b, {}, RetryConfig{}, 1, r.fn());
  ASSERT_TRUE(out.reply);
  EXPECT_EQ(out.reply->text, "answer");
  EXPECT_EQ(out.attempts, 1);
  EXPECT_EQ(out.last_http_status, 200);
  EXPECT_TRUE(out.error.empty());
  EXPECT_GE(out.latency_s, 0.0);
  EXPECT_TRUE(r.sleeps.empty()) << ::testing::PrintToString(r.sleeps);
}

TEST(Retry, BackoffDoublesUpToTheCap) {
  RetryConfig c = no_jitter();
  c.max_attempts = 7;
  c.initial_backoff_s = 0.5;
  c.max_backoff_s = 3.0;
  ScriptedBackend b(std::vector<VlmAttempt>(7, ScriptedBackend::failure(503, true)));
  Recorder r;
  const QueryOutcome out = query_with_retries(b, {}, c, 1, r.fn());
  EXPECT_FALSE(out.reply);
  EXPECT_EQ(out.attempts, 7);
  EXPECT_EQ(b.calls(), 7);
  EXPECT_EQ(r.sleeps, (std::vector<double>{0.5, 1.0, 2.0, 3.0, 3.0, 3.0}));
  EXPECT_TRUE(contains(out.error, "after 7 attempts")) << out.error;
  EXPECT_TRUE(contains(out.error, "HTTP 503")) << out.error;
  EXPECT_EQ(out.last_http_status, 503);
}

TEST(Retry, NonRetryableStopsAtOnce) {
  ScriptedBackend b({ScriptedBackend::failure(503, true), ScriptedBackend::failure(400, false),
                     ScriptedBackend::success()});
  Recorder r;
  const QueryOutcome out = query_with_retries(b, {}, no_jitter(), 1, r.fn());
  EXPECT_FALSE(out.reply);
  EXPECT_EQ(out.attempts, 2);
  EXPECT_EQ(b.calls(), 2);
  EXPECT_EQ(out.last_http_status, 400);
  EXPECT_TRUE(contains(out.error, "HTTP 400")) << out.error;
  EXPECT_EQ(r.sleeps.size(), 1u);
}

TEST(Retry, RetryAfterIsAFloorAndCapped) {
  ScriptedBackend b({ScriptedBackend::failure(429, true, 5.0),
                     ScriptedBackend::failure(429, true, 0.1),
                     ScriptedBackend::failure(429, true, 3600.0), ScriptedBackend::success()});
  Recorder r;
  const QueryOutcome out = query_with_retries(b, {}, no_jitter(), 1, r.fn());
  ASSERT_TRUE(out.reply);
  EXPECT_EQ(out.attempts, 4);
  // 5 s beats the 0.5 s backoff; 0.1 s does not beat 1 s; an hour is capped.
  EXPECT_EQ(r.sleeps, (std::vector<double>{5.0, 1.0, kMaxRetryAfterS}));
}

TEST(Retry, JitterStaysInItsBandAndIsSeeded) {
  RetryConfig c;
  c.max_attempts = 50;
  c.initial_backoff_s = 1.0;
  c.max_backoff_s = 1.0;
  c.jitter = 0.25;
  const auto run = [&](std::uint64_t seed) {
    ScriptedBackend b(std::vector<VlmAttempt>(50, ScriptedBackend::failure(0, true)));
    Recorder r;
    query_with_retries(b, {}, c, seed, r.fn());
    return r.sleeps;
  };
  const auto a = run(42);
  ASSERT_EQ(a.size(), 49u);
  for (double s : a) {
    EXPECT_GE(s, 0.75);
    EXPECT_LE(s, 1.25);
  }
  EXPECT_EQ(a, run(42));
  EXPECT_NE(a, run(43));
}

TEST(Retry, SingleAttemptNeverSleeps) {
  RetryConfig c;
  c.max_attempts = 1;
  ScriptedBackend b({ScriptedBackend::failure(500, true, 2.0)});
  Recorder r;
  const QueryOutcome out = query_with_retries(b, {}, c, 1, r.fn());
  EXPECT_EQ(out.attempts, 1);
  EXPECT_TRUE(r.sleeps.empty()) << ::testing::PrintToString(r.sleeps);
  EXPECT_EQ(out.error, "scripted: HTTP 500");
}

TEST(Retry, DefaultSleepReallyWaits) {
  RetryConfig c = no_jitter();
  c.initial_backoff_s = 0.05;
  ScriptedBackend b({ScriptedBackend::failure(0, true), ScriptedBackend::success()});
  const QueryOutcome out = query_with_retries(b, {}, c, 1);
  ASSERT_TRUE(out.reply);
  EXPECT_GE(out.latency_s, 0.05);
}

TEST(Retry, RejectsConfigsOutOfRange) {
  ScriptedBackend b({});
  RetryConfig c;
  c.max_attempts = 0;
  EXPECT_THROW(query_with_retries(b, {}, c, 1), core::Error);
  c = RetryConfig{};
  c.jitter = 1.0;
  EXPECT_THROW(query_with_retries(b, {}, c, 1), core::Error);
  c = RetryConfig{};
  c.initial_backoff_s = -1;
  EXPECT_THROW(query_with_retries(b, {}, c, 1), core::Error);
  EXPECT_EQ(b.calls(), 0);
}

TEST(Retry, BackoffDelay) {
  const RetryConfig c;
  EXPECT_DOUBLE_EQ(backoff_delay_s(c, 0), 0.5);
  EXPECT_DOUBLE_EQ(backoff_delay_s(c, 3), 4.0);
  EXPECT_DOUBLE_EQ(backoff_delay_s(c, 4), 8.0);
  EXPECT_DOUBLE_EQ(backoff_delay_s(c, 40), 8.0);
}

}  // namespace
}  // namespace ctxmap::reasoning
