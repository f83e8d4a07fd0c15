// The server's security checks (docs/api.md *Security*), as pure functions so they can be
// tested without sockets: loopback detection, the bind rule (a non-loopback bind needs a
// token), constant-time token comparison, Bearer / ?token= extraction, and the Origin rule of
// the WebSocket handshake and of mutating HTTP requests.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace safefall {

// True for 127.0.0.0/8, ::1, "localhost" (and its IPv4-mapped form ::ffff:127.x.y.z).
bool IsLoopbackHost(std::string_view host);

// The bind rule: binding to a non-loopback address requires a non-empty token. Returns false
// and fills *error otherwise.
[[nodiscard]] bool CheckBindSecurity(std::string_view host, std::string_view token,
                                     std::string* error);

// Compares in time independent of where the strings differ.
bool TokenEquals(std::string_view expected, std::string_view given);

// "Bearer T" → T (case-insensitive scheme); empty if the header has another form.
std::string_view BearerToken(std::string_view authorization_header);

// The value of `name` in a request target's query string ("/p?a=1&token=x"), percent-decoded;
// empty if absent.
std::string QueryParam(std::string_view target, std::string_view name);

// The path part of a request target (before '?').
std::string_view TargetPath(std::string_view target);

// Origin rule: an absent Origin (scripts, curl) is allowed; otherwise the Origin must be the
// served origin: http://{127.0.0.1|localhost|[::1]|bind_host}:port, or — only when a token is
// configured (so a rebinding page cannot know it) — "http://" + the request's Host header.
bool OriginAllowed(std::string_view origin, std::string_view host_header,
                   std::string_view bind_host, std::uint16_t port, bool token_configured);

}  // namespace safefall
