// libFuzzer harness: the HTTP/WebSocket front on arbitrary bytes, in memory (Beast's
// test::stream instead of a socket), with the server's own limits:
//   * HTTP: requests read one after another (pipelining) through BoundedRequestParser and the
//     bounded read buffer, as HttpSession does; every failure must be an error code (no throw),
//     and a buffer overflow is classified as a chunk extension or a trailer.
//   * WebSocket (when the first byte is odd): a server stream with the session's options
//     (64 KiB messages, no auto-fragment) accepts a fixed upgrade request and reads frames from
//     the rest; each text message goes through ParseWsMessage.
// Nothing may throw, crash or trip a sanitizer. Seed corpus: tests/fuzz/corpus/http_request/.
#include <boost/asio/io_context.hpp>
#include <boost/beast/_experimental/test/stream.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstddef>
#include <cstdint>
#include <string>

#include "server/api/json_codec.h"
#include "server/api/request_parser.h"

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

namespace {

constexpr std::size_t kHeaderLimit = 8 * 1024;
constexpr std::size_t kBodyLimit = 64 * 1024;

void FuzzHttp(const std::string& input) {
  boost::asio::io_context ioc;
  beast::test::stream remote(ioc), local(ioc);
  local.connect(remote);
  local.append(input);  // what `local` (the server side) reads
  remote.close();       // then EOF
  beast::flat_buffer buffer(safefall::RequestBufferLimit(kHeaderLimit));
  for (int i = 0; i < 64; ++i) {
    safefall::BoundedRequestParser parser(kHeaderLimit, kBodyLimit);
    beast::error_code ec;
    http::read_header(local, buffer, parser, ec);
    if (!ec && !parser.is_done()) http::read(local, buffer, parser, ec);
    if (ec == http::error::buffer_overflow) {
      (void)safefall::OverflowIsChunkExtension(buffer);
      return;
    }
    if (ec) return;
    const auto request = parser.release();
    (void)request.target();
    (void)request.body().size();
    if (!request.keep_alive()) return;
  }
}

void FuzzWebSocket(const std::string& input) {
  boost::asio::io_context ioc;
  beast::test::stream remote(ioc);
  websocket::stream<beast::test::stream> ws(ioc);
  ws.next_layer().connect(remote);
  ws.next_layer().append(
      "GET /api/v1/ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
      "Connection: upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
      "Sec-WebSocket-Version: 13\r\n\r\n");
  ws.next_layer().append(input);
  remote.close();
  ws.read_message_max(64 * 1024);
  ws.auto_fragment(false);
  beast::error_code ec;
  ws.accept(ec);
  if (ec) return;
  beast::flat_buffer buffer;
  for (int i = 0; i < 64; ++i) {
    ws.read(buffer, ec);
    if (ec) return;
    if (ws.got_text()) {
      safefall::WsRequest request;
      safefall::ApiError error;
      (void)safefall::ParseWsMessage(beast::buffers_to_string(buffer.data()), &request, &error);
    }
    buffer.consume(buffer.size());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string input(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) {
    FuzzWebSocket(input);
  } else {
    FuzzHttp(input);
  }
  return 0;
}
