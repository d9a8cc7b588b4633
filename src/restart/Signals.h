#pragma once
// SIGINT and SIGTERM end a run cleanly: the handler only records the signal; the run loop sees it
// after the step in progress, writes a restart file and the pending output, and stops with an
// error (non-zero exit). The record is the one piece of process-wide state in Granula: a signal
// handler can reach nothing else (doc/failure-handling.md).
namespace granula::signals {

/// Installs the handlers (main() only: a test process keeps the default behaviour).
void install_stop_handlers();
/// The signal received since the last clear (0: none).
int pending_stop();
void clear_stop();
/// "SIGTERM", "SIGINT", or the number.
const char* name(int signal);

} // namespace granula::signals
