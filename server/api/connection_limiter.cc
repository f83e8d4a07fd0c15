#include "server/api/connection_limiter.h"

#include <utility>

namespace safefall {

ConnectionLimiter::Slot::Slot(ConnectionLimiter* owner, std::string client)
    : owner_(owner), client_(std::move(client)) {}

ConnectionLimiter::Slot::Slot(Slot&& other) noexcept
    : owner_(std::exchange(other.owner_, nullptr)), client_(std::move(other.client_)) {}

ConnectionLimiter::Slot& ConnectionLimiter::Slot::operator=(Slot&& other) noexcept {
  if (this != &other) {
    Release();
    owner_ = std::exchange(other.owner_, nullptr);
    client_ = std::move(other.client_);
  }
  return *this;
}

ConnectionLimiter::Slot::~Slot() { Release(); }

void ConnectionLimiter::Slot::Release() {
  if (owner_) std::exchange(owner_, nullptr)->Release(client_);
}

ConnectionLimiter::ConnectionLimiter(std::size_t max_total, std::size_t max_per_client)
    : max_total_(max_total), max_per_client_(max_per_client) {}

std::string ConnectionLimiter::ClientKey(const boost::asio::ip::address& address) {
  if (address.is_v4()) return address.to_string();
  const auto v6 = address.to_v6();
  if (v6.is_v4_mapped()) {
    return boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, v6).to_string();
  }
  auto bytes = v6.to_bytes();
  for (std::size_t i = 8; i < bytes.size(); ++i) bytes[i] = 0;  // the /64
  return boost::asio::ip::address_v6(bytes).to_string() + "/64";
}

ConnectionLimiter::Slot ConnectionLimiter::TryAcquire(const boost::asio::ip::address& address,
                                                      Verdict* verdict) {
  std::string key = ClientKey(address);
  std::lock_guard<std::mutex> lock(mutex_);
  if (total_ >= max_total_) {
    *verdict = Verdict::kServerFull;
    return {};
  }
  std::size_t& mine = per_client_[key];
  if (mine >= max_per_client_) {
    *verdict = Verdict::kClientFull;
    if (mine == 0) per_client_.erase(key);
    return {};
  }
  ++mine;
  ++total_;
  *verdict = Verdict::kAdmitted;
  return Slot(this, std::move(key));
}

void ConnectionLimiter::Release(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  --total_;
  auto it = per_client_.find(client);
  if (it != per_client_.end() && --it->second == 0) per_client_.erase(it);
}

std::size_t ConnectionLimiter::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

std::size_t ConnectionLimiter::for_client(const boost::asio::ip::address& address) const {
  const std::string key = ClientKey(address);
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = per_client_.find(key);
  return it == per_client_.end() ? 0 : it->second;
}

}  // namespace safefall
