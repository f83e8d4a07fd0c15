// Internal to server/api: how many connections the server holds, in total and per client, so
// that one client cannot take every slot. A client is an IPv4 address or an IPv6 /64 (one
// host's privacy addresses share a /64); IPv4-mapped IPv6 counts as the IPv4 address.
//
// A Slot is taken at accept and travels with the connection (HTTP → WebSocket upgrade); it is
// given back when the last owner drops it. Thread-safe.
#pragma once

#include <boost/asio/ip/address.hpp>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace safefall {

class ConnectionLimiter {
 public:
  enum class Verdict { kAdmitted, kServerFull, kClientFull };

  class Slot {
   public:
    Slot() = default;
    Slot(Slot&& other) noexcept;
    Slot& operator=(Slot&& other) noexcept;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot();
    explicit operator bool() const { return owner_ != nullptr; }
    const std::string& client() const { return client_; }

   private:
    friend class ConnectionLimiter;
    Slot(ConnectionLimiter* owner, std::string client);
    void Release();
    ConnectionLimiter* owner_ = nullptr;
    std::string client_;
  };

  ConnectionLimiter(std::size_t max_total, std::size_t max_per_client);

  // A slot for a new connection from `address`, or an empty Slot and the reason in *verdict.
  Slot TryAcquire(const boost::asio::ip::address& address, Verdict* verdict);
  std::size_t total() const;
  std::size_t for_client(const boost::asio::ip::address& address) const;

  static std::string ClientKey(const boost::asio::ip::address& address);

 private:
  void Release(const std::string& client);

  const std::size_t max_total_;
  const std::size_t max_per_client_;
  mutable std::mutex mutex_;
  std::size_t total_ = 0;
  std::unordered_map<std::string, std::size_t> per_client_;
};

}  // namespace safefall
