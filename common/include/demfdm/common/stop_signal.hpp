#pragma once

namespace demfdm {

// Graceful stop on SIGINT / SIGTERM. The handler only stores the signal number in a lock-free atomic
// (async-signal-safe) and restores the default action, so run loops poll stop_requested(), close their files
// and exit; a second Ctrl-C (or SIGTERM) then terminates the process at once.

// Installs the handlers for SIGINT and SIGTERM (again after a previous stop; clears no earlier request).
void install_stop_signal_handlers();
// Restores the default action of SIGINT and SIGTERM.
void restore_default_signal_handlers();

// True once SIGINT or SIGTERM arrived (or request_stop() was called).
bool stop_requested() noexcept;
// The signal that asked for the stop (SIGINT, SIGTERM), -1 for request_stop(), 0 if none.
int stop_signal_number() noexcept;

// Programmatic stop (e.g. the peer asked to stop), and reset (tests, or a driver running several stages).
void request_stop() noexcept;
void clear_stop_request() noexcept;

}  // namespace demfdm
