#include "server/nao/nao_link.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <limits>

#include "server/nao/socket_util.h"

namespace safefall {

NaoLink::~NaoLink() { Close(); }

double NaoLink::Now() const { return std::chrono::duration<double>(Clock::now() - epoch_).count(); }

bool NaoLink::Connect(std::string* error, double timeout_s) {
  Close();
  if (timeout_s < 0.0) timeout_s = options_.connect_timeout_s;
  const double deadline = Now() + timeout_s;  // the connect and the hello together
  fd_ = net::ConnectTcp(options_.host, options_.port, timeout_s, error);
  if (fd_ < 0) return false;
  reader_.Clear();
  gate_.Reset();
  last_seq_ = 0;
  // The bridge speaks first.
  std::vector<std::uint8_t> payload;
  for (;;) {
    if (reader_.Next(&payload)) break;
    const double left_s = deadline - Now();
    if (reader_.Broken() || left_s <= 0.0 ||
        !ReadSome(static_cast<int>(std::ceil(std::min(left_s, 0.1) * 1e3)))) {
      *error = "no hello from the bridge at " + options_.host + ":" + std::to_string(options_.port);
      Close();
      return false;
    }
  }
  link::Message m;
  std::string reason;
  if (!link::DecodePayload(payload.data(), payload.size(), &m, &reason) ||
      m.type != link::MsgType::kHello) {
    *error = "the bridge's first frame is not a hello: " + reason;
    Close();
    return false;
  }
  if (m.hello.version != link::kProtocolVersion || m.hello.role != "bridge") {
    *error = "the bridge speaks link protocol " + std::to_string(m.hello.version) +
             ", this server " + std::to_string(link::kProtocolVersion);
    Close();
    return false;
  }
  hello_ = m.hello;
  link::Hello mine;
  mine.role = "server";
  mine.cycle_period_s = 0.0;
  mine.software = std::string("safefall ") + SAFEFALL_VERSION;
  if (!Send(link::EncodeHello(mine))) {
    *error = "cannot send the hello";
    Close();
    return false;
  }
  std::lock_guard<std::mutex> lock(health_mutex_);
  health_ = LinkHealth{};
  health_.connected = true;
  health_.robot = std::string(link::RobotKindName(hello_.robot));
  health_.body_id = hello_.body_id;
  health_.cycle_period_s = hello_.cycle_period_s;
  rate_window_start_s_ = Now();
  rate_window_frames_ = 0;
  last_frame_local_s_ = Now();  // the link is not lost before its first frame is due
  return true;
}

void NaoLink::Close() {
  if (fd_ >= 0) net::Close(&fd_);
  std::lock_guard<std::mutex> lock(health_mutex_);
  health_.connected = false;
  health_.lost = true;
}

bool NaoLink::ReadSome(int timeout_ms) {
  if (fd_ < 0) return false;
  pollfd p[2] = {{fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
  const int rc = poll(p, wake_fd_ >= 0 ? 2 : 1, timeout_ms);
  if (rc <= 0) return true;  // nothing yet
  if (wake_fd_ >= 0 && (p[1].revents & POLLIN)) {
    std::uint64_t drained = 0;
    while (::read(wake_fd_, &drained, sizeof(drained)) > 0) {
    }
    woken_ = true;
  }
  if (!(p[0].revents & (POLLIN | POLLHUP | POLLERR))) return true;
  std::uint8_t buf[16384];
  const ssize_t n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
  if (n > 0) {
    reader_.Append(buf, static_cast<std::size_t>(n));
    return true;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;
  {
    std::lock_guard<std::mutex> lock(health_mutex_);
    health_.last_error = n == 0 ? "the bridge closed the link" : "recv failed";
  }
  Close();
  return false;
}

NaoLink::Wait NaoLink::WaitFrame(double timeout_s, link::SensorMsg* out) {
  const double deadline = Now() + timeout_s;
  std::vector<std::uint8_t> payload;
  for (;;) {
    while (reader_.Next(&payload)) {
      link::Message m;
      std::string reason;
      const double t_local = Now();
      bool accepted = false;
      if (!link::DecodePayload(payload.data(), payload.size(), &m, &reason)) {
        std::lock_guard<std::mutex> lock(health_mutex_);
        ++health_.refused.malformed;
      } else if (m.type == link::MsgType::kHeartbeat) {
        continue;
      } else if (m.type != link::MsgType::kSensor) {
        reason = "unexpected: a " +
                 std::string(m.type == link::MsgType::kHello ? "hello" : "command") +
                 " frame from the bridge";
        std::lock_guard<std::mutex> lock(health_mutex_);
        ++health_.refused.unexpected;
      } else if (gate_.Accept(m.sensor, t_local, &reason)) {
        accepted = true;
      }
      if (!accepted) {
        std::fprintf(stderr, "safefall: link frame refused: %s\n", reason.c_str());
        std::lock_guard<std::mutex> lock(health_mutex_);
        health_.refused.out_of_order = gate_.refusals().out_of_order;
        health_.refused.stale = gate_.refusals().stale;
        health_.last_refusal = reason;
        continue;
      }
      const link::SensorMsg& s = m.sensor;
      std::lock_guard<std::mutex> lock(health_mutex_);
      if (last_seq_ != 0 && s.seq > last_seq_ + 1) health_.dropped += s.seq - last_seq_ - 1;
      last_seq_ = s.seq;
      ++health_.frames;
      health_.lost = false;
      last_frame_local_s_ = t_local;
      ++rate_window_frames_;
      if (t_local - rate_window_start_s_ >= 1.0) {
        health_.rate_hz = rate_window_frames_ / (t_local - rate_window_start_s_);
        rate_window_start_s_ = t_local;
        rate_window_frames_ = 0;
      }
      health_.transit_jitter_s = (t_local - s.t_robot_s) - gate_.clock_offset_s();
      health_.safety = std::string(link::SafetyStateName(s.safety));
      health_.bridge_refused_commands = s.refused_commands;
      health_.last_command_acked = s.last_command_seq;
      health_.chest_button = s.chest_button;
      health_.battery_charge = s.battery_charge;
      health_.hot_joints = false;
      for (int st : s.status) health_.hot_joints = health_.hot_joints || st > 0;
      *out = s;
      return Wait::kFrame;
    }
    if (reader_.Broken()) {
      {
        std::lock_guard<std::mutex> lock(health_mutex_);
        ++health_.refused.oversized;
        health_.last_refusal = reader_.broken_reason();
        health_.last_error = "lost the framing: " + reader_.broken_reason();
      }
      std::fprintf(stderr, "safefall: link closed: %s\n", reader_.broken_reason().c_str());
      Close();
      return Wait::kClosed;
    }
    if (fd_ < 0) return Wait::kClosed;
    const double left = deadline - Now();
    if (left <= 0) {
      if (Lost()) {
        std::lock_guard<std::mutex> lock(health_mutex_);
        health_.lost = true;
      }
      return Wait::kTimeout;
    }
    if (!ReadSome(std::max(1, static_cast<int>(std::ceil(left * 1000.0))))) return Wait::kClosed;
    if (woken_) {
      woken_ = false;
      return Wait::kWoken;
    }
  }
}

bool NaoLink::Lost() const {
  if (fd_ < 0) return true;
  return Now() - last_frame_local_s_ > options_.lost_after_cycles * hello_.cycle_period_s;
}

double NaoLink::SinceLastFrame_s() const {
  if (last_frame_local_s_ < 0.0) return std::numeric_limits<double>::infinity();
  return Now() - last_frame_local_s_;
}

bool NaoLink::Send(const std::vector<std::uint8_t>& frame) {
  if (fd_ < 0) return false;
  if (!net::WriteAll(fd_, frame.data(), frame.size(), 0.005)) {
    {
      std::lock_guard<std::mutex> lock(health_mutex_);
      health_.last_error = "send failed";
    }
    Close();
    return false;
  }
  return true;
}

bool NaoLink::SendCommand(link::CommandMsg command) {
  command.seq = ++command_seq_;
  last_command_frame_ = link::EncodeCommand(command);
  const bool ok = Send(last_command_frame_);
  std::lock_guard<std::mutex> lock(health_mutex_);
  if (ok) ++health_.commands_sent;
  health_.server_latency_s = Now() - last_frame_local_s_;
  health_.server_latency_max_s = std::max(health_.server_latency_max_s, health_.server_latency_s);
  return ok;
}

bool NaoLink::SendHeartbeat() { return Send(link::EncodeHeartbeat({Now()})); }

LinkHealth NaoLink::Health() const {
  std::lock_guard<std::mutex> lock(health_mutex_);
  return health_;
}

}  // namespace safefall
