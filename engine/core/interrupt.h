#pragma once
/// Stopping long work on Ctrl-C (SIGINT) or SIGTERM: the signal only sets a flag; frame loops,
/// batch loops and file writers poll it and throw Interrupted, which unwinds through the normal
/// clean-up (temporary files removed) to main, which exits with ExitCode::kInterrupted.

#include <stdexcept>
#include <string>

namespace sgf {

/// Thrown where work stops because of a signal. `what()` says where it stopped.
class Interrupted : public std::runtime_error {
public:
    explicit Interrupted(const std::string& where);
};

/// Installs the SIGINT and SIGTERM handlers (process-wide, once; idempotent). The first signal
/// requests a stop; a second one of the same kind ends the process at once (default action).
void InstallInterruptHandlers();

/// Whether a stop was requested (async-signal-safe flag; cheap enough to poll per row of work).
bool InterruptRequested();

/// Throws Interrupted naming `where` when a stop was requested.
void ThrowIfInterrupted(const std::string& where);

/// The signal that requested the stop (SIGINT, SIGTERM), 0 when none.
int InterruptSignal();

/// Requests a stop as a signal would (tests of the polling code paths).
void RequestInterrupt(int signal_number);

}  // namespace sgf
