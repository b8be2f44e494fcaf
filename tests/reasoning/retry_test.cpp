// The retry policy against a scripted in-process backend: which failures are retried, how long it
// waits, and what the outcome reports. Sleeping is injected, so nothing here waits.

#include "ctxmap/reasoning/retry.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <mutex>
#include <string>
#include <thread>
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
  // 5 s beats the 0.5 s backoff; 0.1 s does not beat 1 s; an hour is capped at max_backoff_s.
  EXPECT_EQ(r.sleeps, (std::vector<double>{5.0, 1.0, 8.0}));
}

// A server asking for 100000 s stalls no run: every wait is at most max_backoff_s, jitter included.
TEST(Retry, RetryAfterNeverBeyondMaxBackoff) {
  RetryConfig c;
  c.max_attempts = 6;
  c.initial_backoff_s = 0.5;
  c.max_backoff_s = 2.5;
  c.jitter = 0.25;
  ScriptedBackend b(std::vector<VlmAttempt>(6, ScriptedBackend::failure(429, true, 100000.0)));
  Recorder r;
  const QueryOutcome out = query_with_retries(b, {}, c, 3, r.fn());
  EXPECT_FALSE(out.reply);
  ASSERT_EQ(r.sleeps.size(), 5u);
  for (double s : r.sleeps) EXPECT_EQ(s, 2.5);
  EXPECT_DOUBLE_EQ(retry_delay_s(c, 0, 1.0, 100000.0), 2.5);
  EXPECT_DOUBLE_EQ(retry_delay_s(c, 10, 1.25, std::nullopt), 2.5);
  EXPECT_DOUBLE_EQ(retry_delay_s(c, 0, 1.0, std::nullopt), 0.5);
  EXPECT_DOUBLE_EQ(retry_delay_s(c, 0, 1.0, 1.5), 1.5);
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
  c.jitter = 1.5;
  EXPECT_THROW(query_with_retries(b, {}, c, 1), core::Error);
  c = RetryConfig{};
  c.initial_backoff_s = -1;
  EXPECT_THROW(query_with_retries(b, {}, c, 1), core::Error);
  c = RetryConfig{};
  c.initial_backoff_s = 10;  // above max_backoff_s
  try {
    query_with_retries(b, {}, c, 1);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "retry.max_backoff_s");
  }
  EXPECT_EQ(b.calls(), 0);
}

VlmAttempt http(int status) {
  return ScriptedBackend::failure(status, status == 0 || status >= 500);
}

GateConfig gate_config(int fail_fast_after = 3) {
  GateConfig g;
  g.fail_fast_after = fail_fast_after;
  g.deadline_s = 1000;
  g.base_url = "http://127.0.0.1:9/v1";
  g.api_key_env = "CTXMAP_TEST_KEY";
  return g;
}

TEST(RequestGate, ConsecutiveAuthFailuresTripWithOneLineSayingWhatToFix) {
  RequestGate gate(gate_config());
  for (int i = 0; i < 2; ++i) {
    ASSERT_FALSE(gate.acquire());
    gate.release(http(401));
  }
  ASSERT_FALSE(gate.acquire());
  gate.release(http(403));
  const auto no = gate.acquire();
  ASSERT_TRUE(no);
  EXPECT_TRUE(contains(*no, "rejected the API key (HTTP 403) 3 times in a row")) << *no;
  EXPECT_TRUE(contains(*no, "$CTXMAP_TEST_KEY")) << *no;
  EXPECT_EQ(no->find('\n'), std::string::npos);
  EXPECT_EQ(gate.refusal(), no);
  EXPECT_EQ(gate.stop_reason(), *no);
}

TEST(RequestGate, OtherAnswersBreakTheStreak) {
  RequestGate gate(gate_config());
  for (int status : {401, 401, 500, 401, 401, 0, 0, 200, 0, 0, 429, 403, 403}) {
    ASSERT_FALSE(gate.acquire()) << status;
    VlmAttempt a = http(status);
    if (status == 200) a = ScriptedBackend::success();
    gate.release(a);
  }
  EXPECT_FALSE(gate.refusal());
  EXPECT_EQ(gate.stop_reason(), "");
}

TEST(RequestGate, ConnectionFailuresTripAndNameTheServer) {
  RequestGate gate(gate_config(2));
  ScriptedBackend b(std::vector<VlmAttempt>(10, http(0)));
  Recorder r;
  RetryConfig c = no_jitter();
  c.max_attempts = 10;
  const QueryOutcome out = query_with_retries(b, {}, c, 1, r.fn(), &gate);
  EXPECT_EQ(b.calls(), 2);
  EXPECT_EQ(out.attempts, 2);
  EXPECT_TRUE(out.refused);
  EXPECT_TRUE(contains(out.error, "could not connect to http://127.0.0.1:9/v1 2 times in a row"))
      << out.error;
}

TEST(RequestGate, NoKeySentSaysSetTheVariable) {
  GateConfig g = gate_config(1);
  g.key_sent = false;
  RequestGate gate(g);
  ASSERT_FALSE(gate.acquire());
  gate.release(http(401));
  const auto no = gate.refusal();
  ASSERT_TRUE(no);
  EXPECT_TRUE(contains(*no, "none was sent: set $CTXMAP_TEST_KEY")) << *no;
}

// The deadline on an injected clock: waits end at it, and no attempt starts after it.
TEST(RequestGate, DeadlineEndsWaitsAndAttempts) {
  double now = 100.0;
  GateConfig g = gate_config();
  g.deadline_s = 5;
  RequestGate gate(g, [&] { return now; });
  EXPECT_DOUBLE_EQ(gate.remaining_s(), 5.0);
  ScriptedBackend b(std::vector<VlmAttempt>(20, http(503)));
  RetryConfig c = no_jitter();
  c.max_attempts = 20;
  c.initial_backoff_s = 2;
  c.max_backoff_s = 2;
  std::vector<double> sleeps;
  const QueryOutcome out = query_with_retries(
      b, {}, c, 1,
      [&](double s) {
        sleeps.push_back(s);
        now += s;
      },
      &gate);
  EXPECT_EQ(sleeps, (std::vector<double>{2.0, 2.0, 1.0}));
  EXPECT_EQ(b.calls(), 3);
  EXPECT_TRUE(out.refused);
  EXPECT_TRUE(contains(out.error, "deadline passed (reasoning.deadline_s = 5 s)")) << out.error;
  EXPECT_TRUE(gate.refusal());
}

// During a failure streak attempts go one at a time: four threads against a key the server
// rejects send at most max(threads, fail_fast_after) requests, not threads more.
TEST(RequestGate, StreakSerialisesAttempts) {
  RequestGate gate(gate_config(3));
  ScriptedBackend b(std::vector<VlmAttempt>(100, http(401)));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int k = 0; k < 10; ++k)
        query_with_retries(
            b, {}, no_jitter(), 1, [](double) {}, &gate);
    });
  for (auto& t : threads) t.join();
  EXPECT_LE(b.calls(), 4);
  EXPECT_GE(b.calls(), 3);
  EXPECT_TRUE(gate.refusal());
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
