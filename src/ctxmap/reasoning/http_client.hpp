#pragma once
// A minimal blocking HTTPS POST over libcurl, enough for the VLM backends. Each call uses its own
// handle, so calls from several threads never share state.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct HttpResponse {
  int status = 0;  // 0: no HTTP response (connection failure, timeout)
  std::string body;
  std::map<std::string, std::string> headers;  // names lower-cased; the last value wins
  bool timed_out = false;
  // Transport failure, one line; empty when an HTTP response arrived. Never holds request headers,
  // since they carry the API key.
  std::string error;
};

// `headers` are full lines ("Name: value"). The timeout covers the whole exchange, connection
// included. Never throws for transport failures.
HttpResponse post_json(const std::string& url, const std::vector<std::string>& headers,
                       const std::string& body, double timeout_s);

// Base64 (RFC 4648, with padding) for image payloads.
std::string base64_encode(const std::string& bytes);

// Seconds to wait from a Retry-After value: delta-seconds or an HTTP-date (RFC 9110); nullopt when
// it is neither. Dates in the past give 0.
std::optional<double> parse_retry_after(const std::string& value);

// What the backends share in judging a response.
bool is_retryable_status(int status);

// The attempt for a transport failure or a non-2xx response: status, retryability, Retry-After
// and a one-line error "<provider>: HTTP <status>: <provider's message, truncated>". `secret` (the
// API key) is masked should a server echo it back.
VlmAttempt failed_attempt(const HttpResponse& response, const std::string& provider,
                          const std::string& secret);

// One line of at most `max_chars` characters (control characters become spaces), with `secret`
// masked when non-empty.
std::string one_line(const std::string& text, std::size_t max_chars, const std::string& secret);

// The exchange every JSON backend makes: POST, then a 2xx body that is a JSON object. `json` is
// set when it is; otherwise `attempt` is the failure to return as it is.
struct JsonExchange {
  VlmAttempt attempt;  // http_status set; on success the caller adds the reply
  std::optional<nlohmann::json> json;
  std::string body;
  // For a 2xx reply of the wrong shape: "<provider>: HTTP <status> but <what>: <body, one line>".
  VlmAttempt shape_error(const std::string& provider, const std::string& what,
                         const std::string& secret) const;
};
JsonExchange post_for_json(const std::string& url, const std::vector<std::string>& headers,
                           const std::string& body, double timeout_s, const std::string& provider,
                           const std::string& secret);

// An integer member of a JSON object, or 0 (token counts are optional in every provider's reply).
int int_member(const nlohmann::json& object, const char* key);

}  // namespace ctxmap::reasoning
