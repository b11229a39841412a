#include "engine/core/interrupt.h"

#include <signal.h>

#include <atomic>
#include <csignal>

namespace sgf {
namespace {

// Lock-free atomics are async-signal-safe; the handler stores nothing else.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void OnStopSignal(int signal_number) {
    g_signal.store(signal_number, std::memory_order_relaxed);
    // A second Ctrl-C means "now": the default action ends the process.
    std::signal(signal_number, SIG_DFL);
}

}  // namespace

Interrupted::Interrupted(const std::string& where)
    : std::runtime_error("interrupted by " +
                         std::string(InterruptSignal() == SIGTERM ? "SIGTERM" : "SIGINT") +
                         (where.empty() ? std::string() : " " + where)) {}

void InstallInterruptHandlers() {
    struct sigaction action = {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    // No SA_RESTART: a blocking read or sleep returns early, so the poll comes sooner.
    action.sa_flags = 0;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool InterruptRequested() { return g_signal.load(std::memory_order_relaxed) != 0; }

int InterruptSignal() { return g_signal.load(std::memory_order_relaxed); }

void ThrowIfInterrupted(const std::string& where) {
    if (InterruptRequested()) throw Interrupted(where);
}

void RequestInterrupt(int signal_number) {
    g_signal.store(signal_number, std::memory_order_relaxed);
}

}  // namespace sgf
