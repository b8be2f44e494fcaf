#include "ctxmap/reasoning/http_client.hpp"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <mutex>
#include <nlohmann/json.hpp>

namespace ctxmap::reasoning {
namespace {

std::once_flag g_curl_init;

size_t on_body(char* data, size_t size, size_t count, void* user) {
  static_cast<std::string*>(user)->append(data, size * count);
  return size * count;
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

size_t on_header(char* data, size_t size, size_t count, void* user) {
  auto& headers = *static_cast<std::map<std::string, std::string>*>(user);
  const std::string line(data, size * count);
  if (line.rfind("HTTP/", 0) == 0) {
    // A new response starts (after a 100 Continue or a redirect): drop the previous headers.
    headers.clear();
  } else if (const auto colon = line.find(':'); colon != std::string::npos) {
    std::string name = trim(line.substr(0, colon));
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    headers[name] = trim(line.substr(colon + 1));
  }
  return size * count;
}

}  // namespace

HttpResponse post_json(const std::string& url, const std::vector<std::string>& headers,
                       const std::string& body, double timeout_s) {
  std::call_once(g_curl_init, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  HttpResponse response;
  CURL* curl = curl_easy_init();
  if (curl == nullptr) {
    response.error = "cannot create a libcurl handle";
    return response;
  }
  curl_slist* list = curl_slist_append(nullptr, "Content-Type: application/json");
  // curl would otherwise send "Expect: 100-continue" for large bodies (images) and wait for it.
  list = curl_slist_append(list, "Expect:");
  for (const auto& h : headers) list = curl_slist_append(list, h.c_str());

  const long timeout_ms = std::max(1L, std::lround(timeout_s * 1000.0));
  char error_buffer[CURL_ERROR_SIZE] = {0};
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_POST, 1L);
  curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, list);
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, timeout_ms);
  curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, timeout_ms);
  // Signals are not thread-safe; without this libcurl may raise SIGALRM for DNS timeouts.
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_ACCEPT_ENCODING, "");
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, on_body);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &response.body);
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, on_header);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &response.headers);
  curl_easy_setopt(curl, CURLOPT_ERRORBUFFER, error_buffer);

  const CURLcode rc = curl_easy_perform(curl);
  if (rc == CURLE_OK) {
    long status = 0;
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &status);
    response.status = static_cast<int>(status);
  } else {
    response.timed_out = rc == CURLE_OPERATION_TIMEDOUT;
    // libcurl's messages name the host and the failure, never request headers.
    response.error = std::string(curl_easy_strerror(rc));
    if (error_buffer[0] != '\0') response.error += ": " + trim(error_buffer);
    response.body.clear();
    response.headers.clear();
  }
  curl_slist_free_all(list);
  curl_easy_cleanup(curl);
  return response;
}

std::string base64_encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16 |
                   static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                   static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 2]));
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (rest == 2) n |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += rest == 2 ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::optional<double> parse_retry_after(const std::string& value) {
  const std::string v = trim(value);
  if (v.empty()) return std::nullopt;
  if (std::all_of(v.begin(), v.end(), [](unsigned char c) { return std::isdigit(c); })) {
    double seconds = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), seconds);
    if (ec != std::errc() || end != v.data() + v.size()) return std::nullopt;
    return seconds;
  }
  // HTTP-date; curl_getdate understands IMF-fixdate and the obsolete formats.
  const time_t when = curl_getdate(v.c_str(), nullptr);
  if (when < 0) return std::nullopt;
  return std::max(0.0, std::difftime(when, std::time(nullptr)));
}

bool is_retryable_status(int status) {
  return status == 408 || status == 409 || status == 429 || (status >= 500 && status <= 599);
}

std::string one_line(const std::string& text, std::size_t max_chars, const std::string& secret) {
  std::string s = text;
  if (!secret.empty()) {
    for (auto pos = s.find(secret); pos != std::string::npos; pos = s.find(secret, pos + 3))
      s.replace(pos, secret.size(), "***");
  }
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  s = trim(s);
  if (s.size() > max_chars) s = s.substr(0, max_chars) + "...";
  return s;
}

VlmAttempt failed_attempt(const HttpResponse& response, const std::string& provider,
                          const std::string& secret) {
  VlmAttempt a;
  a.http_status = response.status;
  a.timed_out = response.timed_out;
  if (response.status == 0) {
    // No answer at all: a refused connection or a timeout may well pass.
    a.retryable = true;
    a.error = provider + ": " + (response.timed_out ? "timed out: " : "no response: ") +
              one_line(response.error, 200, secret);
    return a;
  }
  a.retryable = is_retryable_status(response.status);
  if (const auto it = response.headers.find("retry-after"); it != response.headers.end())
    a.retry_after_s = parse_retry_after(it->second);
  // Both OpenAI-compatible servers and Gemini answer {"error": {"message": ...}}; others may send
  // a plain string or HTML, of which the start is still the most useful thing to show.
  std::string message = response.body;
  const auto json = nlohmann::json::parse(response.body, nullptr, false);
  if (!json.is_discarded() && json.is_object() && json.contains("error")) {
    const auto& e = json["error"];
    if (e.is_object() && e.contains("message") && e["message"].is_string())
      message = e["message"].get<std::string>();
    else if (e.is_string())
      message = e.get<std::string>();
  }
  a.error = provider + ": HTTP " + std::to_string(response.status);
  if (const std::string m = one_line(message, 200, secret); !m.empty()) a.error += ": " + m;
  return a;
}

VlmAttempt JsonExchange::shape_error(const std::string& provider, const std::string& what,
                                     const std::string& secret) const {
  VlmAttempt a = attempt;
  a.error = provider + ": HTTP " + std::to_string(a.http_status) + " but " + what + ": " +
            one_line(body, 200, secret);
  return a;
}

JsonExchange post_for_json(const std::string& url, const std::vector<std::string>& headers,
                           const std::string& body, double timeout_s, const std::string& provider,
                           const std::string& secret) {
  HttpResponse response = post_json(url, headers, body, timeout_s);
  JsonExchange x;
  if (response.status < 200 || response.status > 299) {
    x.attempt = failed_attempt(response, provider, secret);
    return x;
  }
  x.attempt.http_status = response.status;
  x.body = std::move(response.body);
  auto json = nlohmann::json::parse(x.body, nullptr, false);
  if (json.is_discarded() || !json.is_object()) {
    x.attempt = x.shape_error(provider, "the body is not a JSON object", secret);
    return x;
  }
  x.json = std::move(json);
  return x;
}

int int_member(const nlohmann::json& object, const char* key) {
  return object.is_object() && object.contains(key) && object[key].is_number_integer()
             ? object[key].get<int>()
             : 0;
}

}  // namespace ctxmap::reasoning
