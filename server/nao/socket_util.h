// Thin POSIX socket helpers for the NAO link and the fake NAO (Unix stream sockets, loopback
// TCP with TCP_NODELAY). Every function returns -1 / false and fills *error on failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace safefall::net {

// A listening Unix stream socket at `path` (an existing socket file there is replaced).
int ListenUnix(const std::string& path, std::string* error);
// A listening TCP socket on host:port (port 0: any; the bound port goes to *bound_port).
int ListenTcp(const std::string& host, std::uint16_t port, std::uint16_t* bound_port,
              std::string* error);
// A connected TCP socket with TCP_NODELAY, or -1.
int ConnectTcp(const std::string& host, std::uint16_t port, double timeout_s, std::string* error);
// Accepts one pending connection (non-blocking listener); -1 if none.
int Accept(int listener);
bool SetNonBlocking(int fd);
void SetNoDelay(int fd);
// Writes everything (blocking up to timeout_s in total); false on error or timeout.
bool WriteAll(int fd, const std::uint8_t* data, std::size_t size, double timeout_s);
// Splits "HOST:PORT" (IPv6 as [addr]:port); false with a message on a malformed text.
bool SplitHostPort(const std::string& text, std::string* host, std::uint16_t* port,
                   std::string* error);
void Close(int* fd);

}  // namespace safefall::net
