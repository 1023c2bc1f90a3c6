#include "device_keys.hpp"

#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "smcpc/security/keyed_name.hpp"

namespace smcpc::service {
namespace fs = std::filesystem;

fs::path device_keys_file(const config::Scenario& scenario) {
  const std::string& keys = scenario.devices.keys;
  if (keys.empty()) return {};
  const fs::path p(keys);
  return p.is_absolute() ? p : fs::path(scenario.source).parent_path() / p;
}

namespace {

std::optional<int> hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return std::nullopt;
}

// "FILE:LINE:COLUMN: expected ..., got ..."
[[noreturn]] void refuse(const fs::path& file, std::size_t line, std::size_t column,
                         const std::string& what) {
  throw std::invalid_argument(file.string() + ":" + std::to_string(line) + ":" +
                              std::to_string(column) + ": " + what);
}

// The key a run uses: HMAC-SHA256(file key, "smcpc device frames, run
// <id>"), so that a frame captured in one run verifies in no other; the
// file's key itself without a run id.
devices::FrameKey run_key(const devices::FrameKey& key, const std::string& run) {
  if (run.empty()) return key;
  const std::string hex = security::keyed_digest_hex(
      std::string_view(reinterpret_cast<const char*>(key.data()), key.size()),
      "smcpc device frames, run " + run, 2 * devices::kFrameKeySize);
  devices::FrameKey out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<std::uint8_t>(*hex_digit(hex[2 * i]) << 4 | *hex_digit(hex[2 * i + 1]));
  }
  return out;
}

}  // namespace

devices::FrameKeys device_keys(const config::Scenario& scenario) {
  const fs::path file = device_keys_file(scenario);
  if (file.empty()) return {};
  std::ifstream in(file);
  if (!in) {
    const auto& m = scenario.devices.keys_mark;
    throw std::invalid_argument(m.source + ":" + std::to_string(m.line) + ":" +
                                std::to_string(m.column) + ": devices.keys: cannot read " +
                                file.string());
  }
  std::vector<std::optional<devices::FrameKey>> keys(scenario.agents.size());
  std::string text;
  for (std::size_t n = 1; std::getline(in, text); ++n) {
    const std::string line = text.substr(0, text.find('#'));
    const std::size_t name_at = line.find_first_not_of(" \t\r");
    if (name_at == std::string::npos) continue;  // blank or comment
    const std::size_t name_end = line.find_first_of(" \t", name_at);
    if (name_end == std::string::npos) {
      refuse(file, n, line.size() + 1, "expected an agent name and its key, got only a name");
    }
    const std::string name = line.substr(name_at, name_end - name_at);
    const int agent = scenario.agent_index(name);
    if (agent < 0) refuse(file, n, name_at + 1, "expected an agent of the scenario, got " + name);
    const std::size_t key_at = line.find_first_not_of(" \t", name_end);
    const std::size_t key_end = line.find_last_not_of(" \t\r") + 1;
    const std::string hex =
        key_at == std::string::npos ? "" : line.substr(key_at, key_end - key_at);
    if (hex.size() != 2 * devices::kFrameKeySize) {
      refuse(file, n, (key_at == std::string::npos ? line.size() : key_at) + 1,
             "expected " + std::to_string(2 * devices::kFrameKeySize) + " hex digits, got " +
                 std::to_string(hex.size()) + " characters");
    }
    devices::FrameKey key{};
    for (std::size_t i = 0; i < hex.size(); ++i) {
      const auto d = hex_digit(hex[i]);
      if (!d) {
        refuse(file, n, key_at + i + 1, std::string("expected a hex digit, got '") + hex[i] + "'");
      }
      key[i / 2] = static_cast<std::uint8_t>(key[i / 2] << 4 | *d);
    }
    auto& slot = keys[static_cast<std::size_t>(agent)];
    if (slot) refuse(file, n, name_at + 1, "expected each agent once, got " + name + " again");
    slot = key;
  }
  devices::FrameKeys out;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!keys[i]) {
      throw std::invalid_argument(file.string() +
                                  ": expected a key for every agent, got none for " +
                                  scenario.agents[i].name);
    }
    out.by_agent.push_back(run_key(*keys[i], scenario.transport.run_id));
  }
  return out;
}

std::string new_device_key_file(const config::Scenario& scenario) {
  std::ostringstream out;
  out << "# smcpc device keys for " << scenario.source
      << ": one HMAC-SHA256 key per agent (docs/protocol.md)\n";
  for (const auto& a : scenario.agents) {
    out << a.name << ' ' << security::random_hex(devices::kFrameKeySize) << '\n';
  }
  return out.str();
}

}  // namespace smcpc::service
