#include "smcpc/transport/factory.hpp"

#include <algorithm>
#include <cstdlib>

#include "smcpc/transport/inprocess_bus.hpp"
#ifdef SMCPC_HAVE_FASTDDS
#include "smcpc/transport/fastdds_bus.hpp"
#endif
#ifdef SMCPC_HAVE_CYCLONEDDS
#include "smcpc/transport/cyclonedds_bus.hpp"
#endif

namespace smcpc::transport {

std::vector<std::string> available_vendors() {
  std::vector<std::string> v{"inprocess"};
#ifdef SMCPC_HAVE_FASTDDS
  v.emplace_back("fastdds");
#endif
#ifdef SMCPC_HAVE_CYCLONEDDS
  v.emplace_back("cyclonedds");
#endif
  return v;
}

DdsOptions dds_options(const config::Scenario& sc) {
  DdsOptions o;
  o.domain_id = sc.transport.domain_id;
  o.qos = QosPolicy::defaults(sc.transport.qos.depth);
  o.qos.heartbeat_s = sc.transport.qos.heartbeat;
  for (Topic t : kAllTopics) {
    const auto it = sc.transport.qos.topics.find(std::string(topic_key(t)));
    if (it == sc.transport.qos.topics.end()) continue;
    if (it->second.depth) o.qos[t].depth = *it->second.depth;
    if (it->second.reliable) o.qos[t].reliable = *it->second.reliable;
  }
  // A prediction has N_y + cbar rows, cbar <= max a + max c + max N_y; a
  // command N_u + 1 elements.
  int max_ny = 1, max_nu = 0, max_a = 0, max_c = 0;
  for (const auto& a : sc.agents) {
    max_ny = std::max(max_ny, a.controller.Ny);
    max_nu = std::max(max_nu, a.controller.Nu);
    max_a = std::max(max_a, a.actuator_delay);
  }
  for (const auto& c : sc.clouds) max_c = std::max(max_c, c.intra_delay);
  for (const auto& l : sc.links) max_c = std::max(max_c, l.delay);
  o.limits.agent_count = static_cast<std::uint32_t>(sc.agents.size());
  o.limits.max_rows = 3 * static_cast<std::size_t>(2 * max_ny + max_a + max_c);
  o.limits.max_inputs = 3 * static_cast<std::size_t>(max_nu + 1);
  return o;
}

std::string resolve_vendor(const std::string& configured) {
  const char* env = std::getenv("SMCPC_DDS_VENDOR");
  return env != nullptr && *env != '\0' ? std::string(env) : configured;
}

namespace {

[[noreturn]] void unknown(const std::string& vendor) {
  std::string list;
  for (const auto& v : available_vendors()) list += (list.empty() ? "" : ", ") + v;
  throw UnknownVendor("unknown or not built transport vendor '" + vendor +
                      "'; this build has: " + list);
}

}  // namespace

std::unique_ptr<DdsBus> make_dds_bus(const std::string& vendor, const DdsOptions& options) {
#ifdef SMCPC_HAVE_FASTDDS
  if (vendor == "fastdds") return make_fastdds_bus(options);
#endif
#ifdef SMCPC_HAVE_CYCLONEDDS
  if (vendor == "cyclonedds") return make_cyclonedds_bus(options);
#endif
  (void)options;
  unknown(vendor);
}

std::unique_ptr<runtime::Bus> make_bus(const std::string& vendor, const DdsOptions& options) {
  if (vendor == "inprocess") return std::make_unique<InProcessBus>();
  return make_dds_bus(vendor, options);
}

}  // namespace smcpc::transport
