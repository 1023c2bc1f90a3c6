#include "dds_options.hpp"

#include "lan.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

namespace smcpc::service {

using transport::DdsOptions;
using transport::QosPolicy;
using transport::Topic;

DdsOptions dds_options(const config::Scenario& sc) {
  DdsOptions o;
  o.domain_id = sc.transport.domain_id;
  o.run = sc.transport.run_id;
  o.lan = resolve_lan(sc);
  o.qos = QosPolicy::defaults(sc.transport.qos.depth);
  o.qos.heartbeat_s = sc.transport.qos.heartbeat;
  // Truth: nothing waits for the recorder, so the plant may be many steps
  // ahead of it; a sample lost on the wire is repaired from the writer's
  // history only while it is still there. Unless configured, the history
  // holds the whole run (each agent's every step, at most 100000).
  constexpr long kMostTruth = 100000;
  o.qos[Topic::truth].depth =
      static_cast<int>(std::clamp<long>(sc.timing.steps() + 1, sc.transport.qos.depth, kMostTruth));
  for (Topic t : bus::kTopics) {
    const auto it = sc.transport.qos.topics.find(std::string(bus::topic_key(t)));
    if (it == sc.transport.qos.topics.end()) continue;
    if (it->second.depth) o.qos[t].depth = *it->second.depth;
    if (it->second.reliable) o.qos[t].reliable = *it->second.reliable;
  }
  // A prediction has N_y + cbar rows, cbar <= max a + max c + max N_y (+ the
  // rows network.impairments add for late predictions); a command N_u + 1
  // elements.
  int max_ny = 1, max_nu = 0, max_a = 0, max_c = 0;
  for (const auto& a : sc.agents) {
    max_ny = std::max(max_ny, a.controller.Ny);
    max_nu = std::max(max_nu, a.controller.Nu);
    max_a = std::max(max_a, a.actuator_delay);
  }
  for (const auto& c : sc.clouds) max_c = std::max(max_c, c.intra_delay);
  for (const auto& l : sc.links) max_c = std::max(max_c, l.delay);
  max_c += sc.network.prediction_slack();
  o.limits.agent_count = static_cast<std::uint32_t>(sc.agents.size());
  o.limits.max_rows = 3 * static_cast<std::size_t>(2 * max_ny + max_a + max_c);
  o.limits.max_inputs = 3 * static_cast<std::size_t>(max_nu + 1);
  return o;
}

}  // namespace smcpc::service
