#pragma once
// The parts of the scenario read by files of their own; parse.cpp reads the
// top level, timing, transport, clouds, links, controllers and agents, and
// calls these.

#include <optional>
#include <string_view>
#include <vector>

#include "parse.hpp"
#include "reader.hpp"

namespace smcpc::config::detail {

/// A dotted-quad IPv4 address: four decimal parts 0..255, without leading
/// zeros (which some parsers read as octal), as inet_pton(AF_INET) accepts.
bool is_ipv4(std::string_view text);

/// A list of names; each entry that is a name is kept with its position.
/// `expected` completes "expected ..." when it is not a list.
std::vector<NameRef> read_names(Reader& reader, const Cursor& at, std::string_view expected);

/// One axis of agents[].reference: exactly one of constant, ramp, step, sine.
control::AxisReference read_reference_axis(Reader& reader, const Cursor& at);

/// plant: the model, the thrusters, the disturbances and the VICON model.
void read_plant(Reader& reader, const Cursor& at, PlantConfig& plant);

/// The rows of one host/port map (agents[].board, devices.plant, ...).
struct EndpointRows {
  const SchemaEntry& map;
  const SchemaEntry& host;
  const SchemaEntry& port;
};

/// Where an endpoint's port was given, if it was, and whether it read cleanly.
struct EndpointRead {
  bool ok = true;
  std::optional<Cursor> port;
};

/// Reads the keys present onto `endpoint` (its defaults stay for the others).
EndpointRead read_endpoint(Reader& reader, const Cursor& at, const EndpointRows& rows,
                           UdpEndpoint& endpoint);

/// network: the seed and the impairments (their agent names are resolved by
/// validate.cpp).
void read_network(Reader& reader, const Cursor& at, ParsedScenario& out);

/// devices: the UDP endpoints, the fail-safe and the actuator gateways.
void read_devices(Reader& reader, const Cursor& at, ParsedScenario& out);

}  // namespace smcpc::config::detail
