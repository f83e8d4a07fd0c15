// Internal to server/api: the HTTP request parser with every part of a request inside the
// limits. Beast 1.74's parser bounds the header block (header_limit) and the chunk-data sizes
// (body_limit) but not chunk extensions and trailer fields: a trailer field value of 64 KiB or
// more even throws std::length_error out of the parser (basic_fields stores offsets as
// uint16_t). Here
//   * header fields and trailer fields together count toward `header_limit_bytes` (→ 431),
//   * chunk data and chunk extensions together count toward `body_limit_bytes` (→ 413),
//   * no exception leaves the parser: a field that cannot be stored fails the parse instead.
// The connection's read buffer must also be bounded (RequestBufferLimit): Beast parses a chunk
// line or a trailer block only once all of it is buffered.
#pragma once

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <cstddef>
#include <cstdint>

namespace safefall {

// The most a connection buffers while parsing one request: the header limit plus room for the
// chunk line that follows the header in the same read.
std::size_t RequestBufferLimit(std::size_t header_limit_bytes);

class BoundedRequestParser
    : public boost::beast::http::request_parser<boost::beast::http::string_body> {
 public:
  BoundedRequestParser(std::size_t header_limit_bytes, std::size_t body_limit_bytes);

  // Which limit a failed parse ran into, for the error message.
  bool in_trailer() const { return in_trailer_; }
  std::size_t field_bytes() const { return field_bytes_; }
  std::size_t body_bytes() const { return body_bytes_; }

 private:
  using Base = boost::beast::http::request_parser<boost::beast::http::string_body>;

  void on_field_impl(boost::beast::http::field name, boost::beast::string_view name_string,
                     boost::beast::string_view value, boost::beast::error_code& ec) override;
  void on_chunk_header_impl(std::uint64_t size, boost::beast::string_view extensions,
                            boost::beast::error_code& ec) override;

  const std::size_t header_limit_bytes_;
  const std::size_t body_limit_bytes_;
  std::size_t field_bytes_ = 0;  // header + trailer fields: name ": " value CRLF
  std::size_t body_bytes_ = 0;   // chunk data + chunk extensions
  bool in_trailer_ = false;
};

// Classifies a read that overflowed the bounded buffer (boost::beast::http::error::
// buffer_overflow) after the header: true if the buffered bytes are a chunk line with a data
// chunk (its extension is too long: a body limit), false if they are the last chunk and the
// trailer (a header limit).
bool OverflowIsChunkExtension(const boost::beast::flat_buffer& buffer);

}  // namespace safefall
