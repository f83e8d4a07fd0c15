// The server's end of the link to the bridge on the robot (protocol: link_protocol.h,
// docs/nao.md). One TCP connection with TCP_NODELAY; the caller's thread waits for each sensor
// frame and answers it (the live loop is paced by the robot's frames). Refused frames are
// counted with their reason and never handed out; the link counts as lost when no accepted
// frame came for `lost_after_cycles` robot cycles.
//
// Not thread-safe: one thread calls everything except Health(), which may be called from any.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "server/nao/link_protocol.h"

namespace safefall {

struct NaoLinkOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 7100;
  double connect_timeout_s = 5.0;
  double stale_after_s = 0.05;     // transit delay beyond the fastest frame seen: stale
  double lost_after_cycles = 2.5;  // no accepted frame this long: link lost (< 3 cycles)
};

// What the viewer and the API show of the link (GET /api/v1/robot).
struct LinkHealth {
  bool connected = false;
  bool lost = true;
  std::string robot;  // "V5" | "V6" from the hello
  std::string body_id;
  double cycle_period_s = 0.0;
  double rate_hz = 0.0;  // accepted sensor frames per second, last second
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;  // sequence numbers skipped (cycles the robot did not deliver)
  link::RefusalCounts refused;
  std::uint64_t commands_sent = 0;
  std::uint64_t bridge_refused_commands = 0;
  std::uint64_t last_command_acked = 0;
  double transit_jitter_s = 0.0;      // latest frame's delay beyond the fastest one
  double server_latency_s = 0.0;      // last frame in -> command out (the server's own work)
  double server_latency_max_s = 0.0;  // since connect
  std::string safety = "unknown";     // the bridge's state
  bool hot_joints = false;
  bool chest_button = false;
  double battery_charge = 0.0;
  std::string last_refusal;
  std::string last_error;
};

class NaoLink {
 public:
  explicit NaoLink(NaoLinkOptions options) : options_(std::move(options)) {}
  ~NaoLink();
  NaoLink(const NaoLink&) = delete;
  NaoLink& operator=(const NaoLink&) = delete;

  // Connects and exchanges hellos (waits for the bridge's), both within timeout_s (< 0: the
  // options' connect_timeout_s). False with *error on failure.
  [[nodiscard]] bool Connect(std::string* error, double timeout_s = -1.0);
  bool connected() const { return fd_ >= 0; }
  const link::Hello& hello() const { return hello_; }

  enum class Wait { kFrame, kTimeout, kClosed, kWoken };
  // Waits up to timeout_s for the next accepted sensor frame (refused ones are skipped); returns
  // kWoken early when the wake fd (SetWakeFd) becomes readable (it is drained).
  Wait WaitFrame(double timeout_s, link::SensorMsg* out);
  // An eventfd (or pipe read end) that another thread writes to interrupt WaitFrame; -1: none.
  // Owned by the caller; it must outlive the link or be reset to -1.
  void SetWakeFd(int fd) { wake_fd_ = fd; }
  // Sends a command answering `answers`; stamps seq. Records the frame-in -> command-out time.
  bool SendCommand(link::CommandMsg command);
  bool SendHeartbeat();
  // Fault injection for tests: raw bytes on the link; the last command frame sent again.
  bool SendRaw(const std::vector<std::uint8_t>& bytes) { return Send(bytes); }
  bool ReplayLastCommand() { return !last_command_frame_.empty() && Send(last_command_frame_); }
  void Close();
  // True when no accepted frame came for lost_after_cycles cycles (or not connected).
  bool Lost() const;
  // Seconds since the last accepted sensor frame arrived (infinite before the first).
  double SinceLastFrame_s() const;

  LinkHealth Health() const;
  double cycle_period_s() const { return hello_.cycle_period_s; }

 private:
  using Clock = std::chrono::steady_clock;
  double Now() const;
  bool ReadSome(int timeout_ms);
  bool Send(const std::vector<std::uint8_t>& frame);

  NaoLinkOptions options_;
  int fd_ = -1;
  int wake_fd_ = -1;
  bool woken_ = false;
  link::Hello hello_;
  link::FrameReader reader_;
  link::SensorGate gate_;
  std::uint64_t command_seq_ = 0;
  std::vector<std::uint8_t> last_command_frame_;
  std::uint64_t last_seq_ = 0;
  Clock::time_point epoch_ = Clock::now();
  double last_frame_local_s_ = -1.0;
  double rate_window_start_s_ = 0.0;
  std::uint64_t rate_window_frames_ = 0;
  mutable std::mutex health_mutex_;
  LinkHealth health_;
};

}  // namespace safefall
