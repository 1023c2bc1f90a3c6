#include "smcpc/runtime/command_links.hpp"

#include <algorithm>

namespace smcpc::runtime {

CommandLinks::CommandLinks(const config::Scenario& sc) {
  for (int i = 0; i < static_cast<int>(sc.agents.size()); ++i) {
    agents_.push_back({sc.agents[static_cast<std::size_t>(i)].actuator_delay,
                       LinkImpairment(sc, config::Flow::command, i, i), -1, 0});
  }
}

std::optional<Step> CommandLinks::release(const CommandSample& c) {
  if (c.agent >= agents_.size()) return c.step;
  Agent& a = agents_[c.agent];
  if (a.link.perfect()) return c.step;
  const Delivery d = a.link.at(c.step);
  if (d.lost) {
    ++a.lost;
    return std::nullopt;
  }
  return c.step + d.extra;
}

std::optional<Step> CommandLinks::due(AgentId agent, Step k) {
  if (agent >= agents_.size()) return std::nullopt;
  Agent& a = agents_[agent];
  if (k < a.a) return std::nullopt;
  auto j = a.link.newest_usable(k, 0, std::max<Step>(a.last_due, a.a - 1));
  if (j) a.last_due = *j;
  return j;
}

long CommandLinks::lost(AgentId agent) const {
  return agent < agents_.size() ? agents_[agent].lost : 0;
}

}  // namespace smcpc::runtime
