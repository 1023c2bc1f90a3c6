#pragma once
// Cyclone DDS 0.10 has no API that tells of a participant DDS Security
// refused. Its handshake state machine logs each failure as a warning
// ("Begin handshake reply failed: Certificate not valid: ...") from
// ddsi_handshake.c; a log sink of our own counts those, per DDS domain, and
// writes every message on to stderr as Cyclone's default sink does.

#include <cstdint>

namespace smcpc::transport::cyclonedds {

/// Installs the counting sink (once per process; later calls do nothing).
void count_handshake_failures();

/// The handshakes that failed in this process on `domain_id` since the
/// sink was installed, each retry counted.
std::uint64_t handshake_failures(int domain_id);

}  // namespace smcpc::transport::cyclonedds
