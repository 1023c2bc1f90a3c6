#pragma once
// devices.keys: the key file of a run's device links, one HMAC-SHA256 key
// per agent (docs/protocol.md, "Authenticated frames"). Its format, one line
// per agent, '#' starting a comment:
//
//   abs1 3f9a...e1   (the agent's name, then 64 hex digits: 32 bytes)

#include <filesystem>
#include <string>

#include "smcpc/config/scenario.hpp"
#include "smcpc/devices/frame_mac.hpp"

namespace smcpc::service {

/// devices.keys resolved against the scenario file's directory; empty
/// without the key.
std::filesystem::path device_keys_file(const config::Scenario& scenario);

/// The keys by agent index, each derived for the scenario's run
/// (HMAC-SHA256 of the file's key and the run id, so that a frame of one run
/// verifies in no other; the file's key when there is no run id); empty
/// without devices.keys. Throws
/// std::invalid_argument with FILE:LINE:COLUMN and what was expected when
/// the file cannot be read, a line is malformed, names an agent the
/// scenario does not have or one twice, or an agent has no key.
devices::FrameKeys device_keys(const config::Scenario& scenario);

/// The text of a key file with a fresh random key for every agent of the
/// scenario (smcpc security init).
std::string new_device_key_file(const config::Scenario& scenario);

}  // namespace smcpc::service
