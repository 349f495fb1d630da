#include "gwflow/io/interrupt.hpp"

namespace gwflow {
namespace {
volatile std::sig_atomic_t g_received = 0;

extern "C" void request_stop(int signal) {
  if (g_received == signal) {  // asked twice: stop now, as without the guard
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_received = signal;
}
}  // namespace

InterruptGuard::InterruptGuard() {
  g_received = 0;
  struct sigaction a {};
  a.sa_handler = request_stop;
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, &old_int_);
  sigaction(SIGTERM, &a, &old_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int InterruptGuard::received() { return g_received; }

const char* InterruptGuard::name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal";
}

}  // namespace gwflow
