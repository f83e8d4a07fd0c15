#include "server/api/request_parser.h"

#include <cctype>
#include <exception>

namespace safefall {
namespace {

namespace http = boost::beast::http;

constexpr std::size_t kFieldOverhead = 4;  // ": " and CRLF
constexpr std::size_t kBufferSlack = 1024;

}  // namespace

std::size_t RequestBufferLimit(std::size_t header_limit_bytes) {
  return header_limit_bytes + kBufferSlack;
}

BoundedRequestParser::BoundedRequestParser(std::size_t header_limit_bytes,
                                           std::size_t body_limit_bytes)
    : header_limit_bytes_(header_limit_bytes), body_limit_bytes_(body_limit_bytes) {
  header_limit(static_cast<std::uint32_t>(header_limit_bytes));
  body_limit(body_limit_bytes);
}

void BoundedRequestParser::on_field_impl(http::field name, boost::beast::string_view name_string,
                                         boost::beast::string_view value,
                                         boost::beast::error_code& ec) {
  in_trailer_ = is_header_done();
  field_bytes_ += name_string.size() + value.size() + kFieldOverhead;
  if (field_bytes_ > header_limit_bytes_) {
    ec = http::error::header_limit;
    return;
  }
  try {
    get().insert(name, name_string, value);
  } catch (const std::exception&) {
    // basic_fields refuses names/values it cannot index (std::length_error), or no memory.
    ec = http::error::header_limit;
  }
}

void BoundedRequestParser::on_chunk_header_impl(std::uint64_t size,
                                                boost::beast::string_view extensions,
                                                boost::beast::error_code& ec) {
  if (size == 0) in_trailer_ = true;  // the last chunk: the trailer follows
  const std::uint64_t add = size + extensions.size() + (extensions.empty() ? 0 : 1);
  if (add > body_limit_bytes_ || body_bytes_ + add > body_limit_bytes_) {
    ec = http::error::body_limit;
    return;
  }
  body_bytes_ += static_cast<std::size_t>(add);
}

bool OverflowIsChunkExtension(const boost::beast::flat_buffer& buffer) {
  const auto data = buffer.data();
  const char* p = static_cast<const char*>(data.data());
  const char* end = p + data.size();
  if (end - p >= 2 && p[0] == '\r' && p[1] == '\n') p += 2;  // the CRLF ending the last chunk
  bool nonzero = false, digits = false;
  for (; p < end && std::isxdigit(static_cast<unsigned char>(*p)); ++p) {
    digits = true;
    if (*p != '0') nonzero = true;
  }
  return digits && nonzero;
}

}  // namespace safefall
