#pragma once
// What keeps web pages of other sites from driving a server that trusts its loopback address:
//  - Host must name this server (loopback names and addresses, and the names it is told of), so a page on a
//    DNS name rebound to 127.0.0.1 cannot read it;
//  - a state-changing request from a browser (one with an Origin) must come from this server's own page or
//    an origin it is told to allow, so another site cannot submit or cancel jobs;
//  - a request body must be application/json, which a page cannot send cross-origin without a CORS
//    preflight, and preflights are refused unless the origin is allowed.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cubepack::server {

/// Why a request is refused: its status, the message, and the header at fault.
struct Refusal {
  int status = 403;
  std::string message;
  std::string field;
};

/// The host of a Host header value, lowercased, without its port ("[::1]:8080" → "[::1]"); nullopt when the
/// value is not a host with an optional numeric port.
[[nodiscard]] std::optional<std::string> hostOfHeader(std::string_view host_header);

/// localhost, a name under .localhost, an address in 127.0.0.0/8, or [::1].
[[nodiscard]] bool isLoopbackHost(std::string_view host);

class RequestGuard {
 public:
  /// `hosts`: names or addresses besides loopback that Host may give (an IPv6 address in brackets);
  /// `origins`: origins (scheme://host[:port]) whose pages may call the API across origins.
  RequestGuard(std::vector<std::string> hosts, std::vector<std::string> origins);

  [[nodiscard]] std::optional<Refusal> checkHost(std::string_view host_header) const;
  /// For POST, PUT, PATCH and DELETE: an absent Origin (not a browser), this server's own (http or https
  /// with the request's Host), or an allowed one passes.
  [[nodiscard]] std::optional<Refusal> checkOrigin(std::string_view origin, std::string_view host_header) const;
  /// For a request with a body: its media type must be application/json.
  [[nodiscard]] std::optional<Refusal> checkContentType(std::string_view content_type) const;
  /// The origin is one of those allowed across origins.
  [[nodiscard]] bool allowsOrigin(std::string_view origin) const;

 private:
  std::vector<std::string> hosts_;
  std::vector<std::string> origins_;
};

}  // namespace cubepack::server
