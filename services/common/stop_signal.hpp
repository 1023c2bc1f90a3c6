#pragma once
// SIGINT and SIGTERM ask a long-running executable to stop: its loop checks
// stop_requested() and returns, so that destructors run (DDS participants
// deleted, no shared-memory files left, sockets closed, stats written).

#include <string>

namespace smcpc::service {

/// Installs the handlers (idempotent). A second signal while stopping is
/// left to the default action, so a stuck process can still be killed.
void install_stop_handlers();
bool stop_requested();
/// The signal that asked to stop, or 0.
int stop_signal();
/// "signal N", for logs and --stats ("stopped_by").
std::string stop_reason();

}  // namespace smcpc::service
