#include "gwflow/io/heartbeat.hpp"

namespace gwflow {

namespace {
thread_local HeartbeatListener* listener = nullptr;
}

void heartbeat(const Beat& beat) {
  if (listener) (*listener)(beat);
}

HeartbeatScope::HeartbeatScope(HeartbeatListener l) : previous_(listener), listener_(std::move(l)) { listener = &listener_; }

HeartbeatScope::~HeartbeatScope() { listener = previous_; }

}  // namespace gwflow
