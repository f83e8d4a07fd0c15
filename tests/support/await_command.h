// Blocks until a LiveSession command's reply arrives, at most 30 s (test convenience only: the API
// never blocks).
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <memory>

#include "server/session/live_session.h"

namespace safefall::testing {

inline CommandOutcome Await(const std::function<void(LiveSession::Done)>& send) {
  auto promise = std::make_shared<std::promise<CommandOutcome>>();
  auto future = promise->get_future();
  send([promise](CommandOutcome o) { promise->set_value(std::move(o)); });
  if (future.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
    ADD_FAILURE() << "no reply within 30 s";
    return {};
  }
  return future.get();
}

}  // namespace safefall::testing
