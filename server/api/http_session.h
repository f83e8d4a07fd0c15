// Internal to server/api: one HTTP/1.1 connection. Reads one request at a time through the
// BoundedRequestParser (header + trailer fields ≤ header_limit_bytes → 431, chunk data +
// extensions ≤ body_limit_bytes → 413, other malformed input → 400; the read buffer is bounded
// too). The request line and headers must arrive within http_header_timeout_s of the start of
// the request; between requests a keep-alive connection may stay idle for http_idle_timeout_s;
// a body must arrive within http_idle_timeout_s of its header. Routes /api/v1/* to ApiService,
// serves static files from the web root, and hands WebSocket upgrades of /api/v1/ws (after the
// Origin and token checks) to WsSession together with the connection's slot. An exception
// thrown while a request is handled is answered with 500 and closes this connection only.
#pragma once

#include <array>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>
#include <string>

#include "server/api/connection_limiter.h"
#include "server/api/request_parser.h"
#include "server/api/server_context.h"

namespace safefall {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  using Response = boost::beast::http::response<boost::beast::http::string_body>;

  HttpSession(tcp::socket&& socket, ApiServer::Impl& server, ConnectionLimiter::Slot slot);
  ~HttpSession();
  void Run();
  // Any thread: finish the response in progress (if any), then close.
  void Shutdown();
  void ForceClose();

 private:
  void DoRead();
  void WaitForRequest();
  void ReadHeader();
  void OnHeader(beast::error_code ec, std::size_t bytes);
  void OnRead(beast::error_code ec, std::size_t bytes);
  // Answers a failed read (limits → 413/431, malformed → 400) or closes; true if it did.
  bool HandleReadError(beast::error_code ec);
  void Handle(Request request);
  void HandleGuarded(Request request);
  void HandleApi(const Request& request, const std::string& path);
  void HandleStatic(const Request& request, const std::string& path);
  void Upgrade(Request request, const std::string& path);
  bool CheckMutationAllowed(const Request& request);
  void RunMutation(const Request& request, void (ApiService::*op)(const nlohmann::json&, ApiReply));
  void SendJson(int status, std::string body, bool head = false);
  void SendError(const ApiError& error, bool close = false, int status = 0);
  void Send(Response response);
  void OnWrite(bool close, beast::error_code ec, std::size_t bytes);
  void DoClose();
  void Drain();

  beast::tcp_stream stream_;
  ApiServer::Impl& server_;
  ConnectionLimiter::Slot slot_;
  beast::flat_buffer buffer_;
  std::optional<BoundedRequestParser> parser_;
  std::uint64_t requests_ = 0;  // completed on this connection
  std::shared_ptr<Response> response_;
  bool busy_ = false;         // a request is being handled or its response written
  bool close_after_ = false;  // shutdown requested
  bool keep_alive_ = true;    // of the request being handled
  unsigned version_ = 11;
  std::string allow_;  // Allow header for 405
  bool closing_ = false;
  std::array<char, 4096> drain_buffer_{};
  std::size_t drained_bytes_ = 0;
};

}  // namespace safefall
