#pragma once
// A long computation's heartbeat: where its iterations are, for a progress line. The solvers beat
// at each Newton iteration, continuation step and fit iteration; nothing listens unless a front
// end installs a listener on the thread that runs the computation (StatusLine, progress.hpp), so a
// beat with no listener costs the test of one thread-local pointer.
#include <functional>

namespace gwflow {

struct Beat {
  const char* stage;    // what is iterating: "Newton", "continuation", "fit"
  int count;            // its iteration or step
  const char* measure;  // what `value` is: "|r|", "λ", "cost"
  double value;
};

using HeartbeatListener = std::function<void(const Beat&)>;

// Hands `beat` to this thread's listener, if it has one.
void heartbeat(const Beat& beat);

// Installs `listener` on this thread while it lives; the listener it replaced comes back after.
class HeartbeatScope {
 public:
  explicit HeartbeatScope(HeartbeatListener listener);
  ~HeartbeatScope();
  HeartbeatScope(const HeartbeatScope&) = delete;
  HeartbeatScope& operator=(const HeartbeatScope&) = delete;

 private:
  HeartbeatListener* previous_;
  HeartbeatListener listener_;
};

}  // namespace gwflow
