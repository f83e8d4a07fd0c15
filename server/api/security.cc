#include "server/api/security.h"

#include <boost/asio/ip/address.hpp>
#include <cctype>

namespace safefall {
namespace {

bool IEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string PercentDecode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && HexValue(s[i + 1]) >= 0 && HexValue(s[i + 2]) >= 0) {
      out.push_back(static_cast<char>(HexValue(s[i + 1]) * 16 + HexValue(s[i + 2])));
      i += 2;
    } else if (s[i] == '+') {
      out.push_back(' ');
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

}  // namespace

bool IsLoopbackHost(std::string_view host) {
  if (IEquals(host, "localhost")) return true;
  std::string h(host);
  if (h.size() > 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  boost::system::error_code ec;
  const boost::asio::ip::address address = boost::asio::ip::make_address(h, ec);
  if (ec) return false;
  if (address.is_loopback()) return true;
  if (address.is_v6() && address.to_v6().is_v4_mapped()) {
    return boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, address.to_v6())
        .is_loopback();
  }
  return false;
}

bool CheckBindSecurity(std::string_view host, std::string_view token, std::string* error) {
  if (IsLoopbackHost(host) || !token.empty()) return true;
  if (error) {
    *error = "refusing to listen on non-loopback address " + std::string(host) +
             " without --token (anyone on the network could control the robot)";
  }
  return false;
}

bool TokenEquals(std::string_view expected, std::string_view given) {
  // Time depends on the expected length only, not on where the strings differ.
  if (expected.empty()) return false;
  std::size_t diff = expected.size() ^ given.size();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    diff |= static_cast<unsigned char>(expected[i]) ^ g;
  }
  return diff == 0;
}

std::string_view BearerToken(std::string_view header) {
  constexpr std::string_view kScheme = "bearer ";
  if (header.size() <= kScheme.size() || !IEquals(header.substr(0, kScheme.size()), kScheme)) {
    return {};
  }
  std::string_view t = header.substr(kScheme.size());
  while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
  while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
  return t;
}

std::string_view TargetPath(std::string_view target) {
  const std::size_t q = target.find('?');
  return q == std::string_view::npos ? target : target.substr(0, q);
}

std::string QueryParam(std::string_view target, std::string_view name) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (PercentDecode(pair.substr(0, eq)) == name) {
      return eq == std::string_view::npos ? std::string() : PercentDecode(pair.substr(eq + 1));
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return {};
}

bool OriginAllowed(std::string_view origin, std::string_view host_header,
                   std::string_view bind_host, std::uint16_t port, bool token_configured) {
  if (origin.empty()) return true;
  const std::string suffix = ":" + std::to_string(port);
  for (std::string_view h :
       {std::string_view("127.0.0.1"), std::string_view("localhost"), std::string_view("[::1]")}) {
    if (IEquals(origin, "http://" + std::string(h) + suffix)) return true;
  }
  const bool wildcard = bind_host == "0.0.0.0" || bind_host == "::" || bind_host.empty();
  if (!wildcard) {
    const bool v6 = bind_host.find(':') != std::string_view::npos && bind_host.front() != '[';
    const std::string host = v6 ? "[" + std::string(bind_host) + "]" : std::string(bind_host);
    if (IEquals(origin, "http://" + host + suffix)) return true;
  }
  if (token_configured && !host_header.empty() &&
      IEquals(origin, "http://" + std::string(host_header))) {
    return true;
  }
  return false;
}

}  // namespace safefall
