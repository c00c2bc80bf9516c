// InterruptGuard (interrupt.hpp): the signal handler only stores to a lock-free atomic, which is
// all a handler may safely do.
#include "interrupt.hpp"

#include <csignal>

namespace tableclear::cli {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the handler needs a lock-free flag");

struct sigaction g_previous_int, g_previous_term;

extern "C" void onInterrupt(int) { g_interrupted.store(true, std::memory_order_relaxed); }

}  // namespace

InterruptGuard::InterruptGuard() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  // Once: the handler resets itself to the default, so that a second Ctrl-C kills at once.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

bool InterruptGuard::interrupted() { return g_interrupted.load(std::memory_order_relaxed); }

Termination InterruptGuard::termination() { return Termination::onFlag(g_interrupted); }

}  // namespace tableclear::cli
