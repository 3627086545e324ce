#include "cubepack/server/request_guard.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>

namespace cubepack::server {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

bool allDigits(std::string_view text) {
  return !text.empty() && text.size() <= 5 &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// Printable text of a header for a message: at most 100 characters, control characters as '?'.
std::string shown(std::string_view text) {
  std::string out(text.substr(0, 100));
  for (auto& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return out;
}

}  // namespace

std::optional<std::string> hostOfHeader(std::string_view value) {
  value = trimmed(value);
  if (value.empty()) return std::nullopt;
  std::string_view host = value, port;
  if (value.front() == '[') {
    const auto close = value.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    host = value.substr(0, close + 1);
    const auto rest = value.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return std::nullopt;
      port = rest.substr(1);
      if (!allDigits(port)) return std::nullopt;
    }
  } else {
    const auto colon = value.find(':');
    if (colon != std::string_view::npos) {
      host = value.substr(0, colon);
      port = value.substr(colon + 1);
      if (!allDigits(port)) return std::nullopt;
    }
  }
  for (const char c : host)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '[' || c == ']' ||
          c == ':'))
      return std::nullopt;
  if (host.empty()) return std::nullopt;
  std::string out = lower(host);
  if (out.size() > 1 && out.back() == '.') out.pop_back();  // "localhost." is "localhost"
  return out;
}

bool isLoopbackHost(std::string_view host) {
  if (host == "localhost" || host == "[::1]") return true;
  constexpr std::string_view kLocal = ".localhost";
  if (host.size() > kLocal.size() && host.substr(host.size() - kLocal.size()) == kLocal) return true;
  in_addr address{};
  const std::string text(host);
  return inet_pton(AF_INET, text.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

RequestGuard::RequestGuard(std::vector<std::string> hosts, std::vector<std::string> origins) {
  for (const auto& h : hosts)
    if (const auto host = hostOfHeader(h)) hosts_.push_back(*host);
  for (const auto& o : origins) {
    std::string origin = lower(trimmed(o));
    while (!origin.empty() && origin.back() == '/') origin.pop_back();
    origins_.push_back(origin);
  }
}

std::optional<Refusal> RequestGuard::checkHost(std::string_view host_header) const {
  if (trimmed(host_header).empty())
    return Refusal{403, "the request has no Host header", "Host"};
  const auto host = hostOfHeader(host_header);
  if (host && (isLoopbackHost(*host) || std::find(hosts_.begin(), hosts_.end(), *host) != hosts_.end()))
    return std::nullopt;
  return Refusal{403,
                 "Host " + shown(host_header) +
                     " is not a name of this server (a page on another name may have been pointed at it); "
                     "start the server with --allow-host " + (host ? shown(*host) : std::string("NAME")) +
                     " if this is one of its names",
                 "Host"};
}

std::optional<Refusal> RequestGuard::checkOrigin(std::string_view origin, std::string_view host_header) const {
  origin = trimmed(origin);
  if (origin.empty()) return std::nullopt;
  const std::string given = lower(origin);
  const std::string host = lower(trimmed(host_header));
  if (!host.empty() && (given == "http://" + host || given == "https://" + host)) return std::nullopt;
  if (allowsOrigin(given)) return std::nullopt;
  return Refusal{403,
                 "requests from the page of another site are refused: Origin " + shown(origin) +
                     " is not this server's own page (start the server with --allow-origin " + shown(origin) +
                     " to let that page use the API)",
                 "Origin"};
}

std::optional<Refusal> RequestGuard::checkContentType(std::string_view content_type) const {
  std::string_view media = content_type.substr(0, content_type.find(';'));
  if (lower(trimmed(media)) == "application/json") return std::nullopt;
  return Refusal{415,
                 "the request body must be JSON sent with Content-Type: application/json (it came as " +
                     (trimmed(content_type).empty() ? std::string("no Content-Type") : shown(trimmed(content_type))) +
                     ")",
                 "Content-Type"};
}

bool RequestGuard::allowsOrigin(std::string_view origin) const {
  const std::string given = lower(trimmed(origin));
  return given != "null" && std::find(origins_.begin(), origins_.end(), given) != origins_.end();
}

}  // namespace cubepack::server
