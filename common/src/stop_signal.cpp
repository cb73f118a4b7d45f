#include "demfdm/common/stop_signal.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace demfdm {

namespace {

// Lock-free, so storing from the handler is async-signal-safe.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void demfdm_stop_signal_handler(int signal_number) {
  g_stop_signal.store(signal_number, std::memory_order_relaxed);
  // SA_RESETHAND already restored the default action: the next signal terminates the process.
}

void set_action(int signal_number, bool install) {
  struct sigaction action {};
  sigemptyset(&action.sa_mask);
  if (install) {
    action.sa_handler = demfdm_stop_signal_handler;
    // One-shot: a second Ctrl-C kills. No SA_RESTART, so blocking calls return EINTR and loops can look.
    action.sa_flags = SA_RESETHAND;
  } else {
    action.sa_handler = SIG_DFL;
  }
  if (::sigaction(signal_number, &action, nullptr) != 0) {
    throw std::runtime_error(std::string("cannot install signal handler: ") + std::strerror(errno));
  }
}

}  // namespace

void install_stop_signal_handlers() {
  set_action(SIGINT, true);
  set_action(SIGTERM, true);
}

void restore_default_signal_handlers() {
  set_action(SIGINT, false);
  set_action(SIGTERM, false);
}

bool stop_requested() noexcept { return g_stop_signal.load(std::memory_order_relaxed) != 0; }
int stop_signal_number() noexcept { return g_stop_signal.load(std::memory_order_relaxed); }
void request_stop() noexcept { g_stop_signal.store(-1, std::memory_order_relaxed); }
void clear_stop_request() noexcept { g_stop_signal.store(0, std::memory_order_relaxed); }

}  // namespace demfdm
