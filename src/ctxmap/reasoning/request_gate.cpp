#include "ctxmap/reasoning/request_gate.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace ctxmap::reasoning {

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

RequestGate::RequestGate(GateConfig config, ClockFn now)
    : config_(std::move(config)), now_(now ? std::move(now) : ClockFn(&steady_seconds)) {
  deadline_ = now_() + config_.deadline_s;
}

double RequestGate::remaining_s() const {
  return std::max(0.0, deadline_ - now_());
}

std::optional<std::string> RequestGate::refusal_locked() const {
  std::optional<std::string> no;
  if (!tripped_.empty())
    no = tripped_;
  else if (remaining_s() <= 0)
    no = fmt::format(
        "the reasoning stage's deadline passed (reasoning.deadline_s = {:g} s) before this object "
        "was answered: raise the deadline, or re-run to ask the remaining objects",
        config_.deadline_s);
  if (no && refused_.empty()) refused_ = *no;
  return no;
}

std::string RequestGate::stop_reason() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

std::optional<std::string> RequestGate::refusal() const {
  std::lock_guard lock(mutex_);
  return refusal_locked();
}

std::optional<std::string> RequestGate::acquire() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock,
                [&] { return streak_ == Streak::kNone || in_flight_ == 0 || !tripped_.empty(); });
  if (auto no = refusal_locked()) return no;
  ++in_flight_;
  return std::nullopt;
}

void RequestGate::abandon() {
  std::lock_guard lock(mutex_);
  --in_flight_;
  changed_.notify_all();
}

void RequestGate::release(const VlmAttempt& a) {
  std::lock_guard lock(mutex_);
  --in_flight_;
  const bool auth = a.http_status == 401 || a.http_status == 403;
  const bool connection = a.http_status == 0 && !a.timed_out && !a.reply;
  const Streak kind = auth ? Streak::kAuth : connection ? Streak::kConnection : Streak::kNone;
  count_ = kind == Streak::kNone ? 0 : kind == streak_ ? count_ + 1 : 1;
  streak_ = kind;
  if (tripped_.empty() && count_ >= config_.fail_fast_after) {
    if (kind == Streak::kAuth && config_.key_sent)
      tripped_ = fmt::format(
          "the endpoint rejected the API key (HTTP {}) {} times in a row: check ${} "
          "(reasoning.backend.api_key_env names the variable)",
          a.http_status, count_, config_.api_key_env);
    else if (kind == Streak::kAuth)
      tripped_ = fmt::format(
          "the endpoint wants an API key (HTTP {}) {} times in a row, and none was sent: set ${} "
          "(or name another variable in reasoning.backend.api_key_env)",
          a.http_status, count_, config_.api_key_env);
    else
      tripped_ = fmt::format(
          "could not connect to {} {} times in a row ({}): check that the server runs and "
          "reasoning.backend.base_url",
          config_.base_url, count_, a.error);
  }
  changed_.notify_all();
}

}  // namespace ctxmap::reasoning
