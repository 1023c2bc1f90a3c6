#include "smcpc/config/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace smcpc::config {

int NetworkConfig::prediction_slack() const {
  int extra = 0;
  bool lossy = false;
  for (const auto& e : impairments) {
    if (e.flow != Flow::prediction && e.flow != Flow::any) continue;
    extra += e.extra_delay[1];
    lossy = lossy || e.loss > 0.0;
  }
  return extra + (lossy ? kLossBridgeSteps : 0);
}

long Timing::steps() const {
  return std::lround(duration / sample_time);
}

int Scenario::agent_index(const std::string& agent_name) const {
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (agents[i].name == agent_name) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

int Scenario::cloud_of(int agent) const {
  const std::string& agent_name = agents.at(static_cast<std::size_t>(agent)).name;
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    const auto& hosted = clouds[c].agents;
    if (std::find(hosted.begin(), hosted.end(), agent_name) != hosted.end()) {
      return static_cast<int>(c);
    }
  }
  return -1;
}

int Scenario::controller_delay(int i, int j) const {
  const int ci = cloud_of(i);
  const int cj = cloud_of(j);
  if (ci < 0 || cj < 0) {
    throw std::out_of_range("controller_delay: agent is on no cloud");
  }
  if (ci == cj) {
    return clouds[static_cast<std::size_t>(ci)].intra_delay;
  }
  const std::string& a = clouds[static_cast<std::size_t>(ci)].name;
  const std::string& b = clouds[static_cast<std::size_t>(cj)].name;
  for (const Link& link : links) {
    if ((link.clouds[0] == a && link.clouds[1] == b) ||
        (link.clouds[0] == b && link.clouds[1] == a)) {
      return link.delay;
    }
  }
  throw std::out_of_range("controller_delay: no link between clouds '" + a + "' and '" + b + "'");
}

std::vector<int> Scenario::neighbor_indices(int i) const {
  std::vector<int> indices;
  for (const std::string& neighbor : agents.at(static_cast<std::size_t>(i)).neighbors) {
    indices.push_back(agent_index(neighbor));
  }
  return indices;
}

}  // namespace smcpc::config
