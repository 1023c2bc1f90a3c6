#pragma once
// What a scenario asks of the DDS transport. It lives here, above both the
// configuration and the transport, so that no transport backend links the
// YAML parser.

#include "smcpc/config/scenario.hpp"
#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::service {

/// The DDS options a scenario asks for: its domain and run id, the QoS of
/// transport.qos with its per-topic overrides (on top of the defaults:
/// reliable, keep-last, transient-local but status; status with deadline and
/// liveliness), sample limits derived from its agents and horizons, and with
/// transport.network: lan this host's interface (lan.hpp; throws
/// std::invalid_argument when it does not exist here).
transport::DdsOptions dds_options(const config::Scenario& scenario);

}  // namespace smcpc::service
