#include "validate.hpp"

#include <algorithm>
#include <cstddef>
#include <map>
#include <queue>
#include <span>
#include <string_view>
#include <utility>

#include "suggest.hpp"

namespace smcpc::config::detail {
namespace {

// "line 5", or "other.yaml line 5" when the first one is in another source.
std::string line_of(const SourceMark& first, const SourceMark& here) {
  const std::string line = "line " + std::to_string(first.line);
  return first.source == here.source ? line : first.source + " " + line;
}

// "; agents: a, b", or nothing when there are none to list.
std::string listing(const std::string& label, std::span<const std::string_view> names) {
  return names.empty() ? std::string() : "; " + label + ": " + join(names);
}

// "k", "k+3", "k-1".
std::string step(int offset) {
  if (offset == 0) {
    return "k";
  }
  return offset > 0 ? "k+" + std::to_string(offset) : "k" + std::to_string(offset);
}

/// Agent i reads agent j's prediction, c_ij steps old.
struct Edge {
  int i = 0;
  int j = 0;
  SourceMark mark;  ///< j in i's neighbour list
  int delay = 0;
  bool delay_ok = false;   ///< delay known and valid
  SourceMark delay_mark;   ///< where the delay is set
  std::string delay_name;  ///< "cloud 'a' intra_delay" or "link a-b delay"
};

class Validator {
 public:
  Validator(const ParsedScenario& parsed, Diagnostics& diagnostics)
      : p_(parsed), s_(parsed.scenario), d_(diagnostics) {}

  void run() {
    index_agents();
    index_clouds();
    place_agents();
    index_links();
    collect_edges();
    check_prediction_rows();
    check_zero_delay_loops();
    check_gateways();
    check_impairments();
  }

 private:
  void index_agents() {
    duplicate_agent_.assign(s_.agents.size(), false);
    for (std::size_t i = 0; i < s_.agents.size(); ++i) {
      const std::string& name = s_.agents[i].name;
      const auto [it, inserted] = agent_.emplace(name, static_cast<int>(i));
      if (inserted) {
        agent_names_.push_back(name);
      } else {
        duplicate_agent_[i] = true;
        d_.error(
            p_.agents[i].name,
            "duplicate agent name '" + name + "' (first at " +
                line_of(p_.agents[static_cast<std::size_t>(it->second)].name, p_.agents[i].name) +
                ")");
      }
    }
  }

  void index_clouds() {
    duplicate_cloud_.assign(s_.clouds.size(), false);
    for (std::size_t c = 0; c < s_.clouds.size(); ++c) {
      const std::string& name = s_.clouds[c].name;
      const auto [it, inserted] = cloud_.emplace(name, static_cast<int>(c));
      if (inserted) {
        cloud_names_.push_back(name);
      } else {
        duplicate_cloud_[c] = true;
        d_.error(
            p_.clouds[c].name,
            "duplicate cloud name '" + name + "' (first at " +
                line_of(p_.clouds[static_cast<std::size_t>(it->second)].name, p_.clouds[c].name) +
                ")");
      }
    }
  }

  void place_agents() {
    host_.assign(s_.agents.size(), -1);
    std::vector<SourceMark> placed_at(s_.agents.size());
    for (std::size_t c = 0; c < s_.clouds.size(); ++c) {
      const std::string& cloud = s_.clouds[c].name;
      for (const NameRef& entry : p_.clouds[c].agents) {
        const auto it = agent_.find(entry.name);
        if (it == agent_.end()) {
          d_.error(entry.mark, "cloud '" + cloud + "' lists unknown agent '" + entry.name + "'" +
                                   did_you_mean(entry.name, agent_names_) +
                                   listing("agents", agent_names_));
          continue;
        }
        const auto a = static_cast<std::size_t>(it->second);
        if (host_[a] == static_cast<int>(c)) {
          d_.error(entry.mark,
                   "agent '" + entry.name + "' is listed twice in cloud '" + cloud + "'");
        } else if (host_[a] >= 0) {
          d_.error(entry.mark, "agent '" + entry.name + "' is on two clouds, '" +
                                   s_.clouds[static_cast<std::size_t>(host_[a])].name + "' (" +
                                   line_of(placed_at[a], entry.mark) + ") and '" + cloud +
                                   "'; an agent's controller runs on exactly one cloud");
        } else {
          host_[a] = static_cast<int>(c);
          placed_at[a] = entry.mark;
        }
      }
    }
    for (std::size_t a = 0; a < s_.agents.size(); ++a) {
      if (host_[a] < 0 && !duplicate_agent_[a]) {
        d_.error(p_.agents[a].name,
                 "agent '" + s_.agents[a].name + "' is on no cloud" +
                     (cloud_names_.empty()
                          ? std::string()
                          : "; list it in the agents of one of: " + join(cloud_names_)));
      }
    }
  }

  void index_links() {
    for (std::size_t l = 0; l < s_.links.size(); ++l) {
      const LinkMarks& marks = p_.links[l];
      bool known = true;
      for (const NameRef& entry : marks.clouds) {
        if (!cloud_.contains(entry.name)) {
          d_.error(entry.mark, "link names unknown cloud '" + entry.name + "'" +
                                   did_you_mean(entry.name, cloud_names_) +
                                   listing("clouds", cloud_names_));
          known = false;
        }
      }
      if (!known) {
        continue;
      }
      const int a = cloud_.at(s_.links[l].clouds[0]);
      const int b = cloud_.at(s_.links[l].clouds[1]);
      if (a == b) {
        d_.error(marks.clouds[1].mark, "a link from cloud '" + s_.links[l].clouds[0] +
                                           "' to itself; its controllers use intra_delay");
        continue;
      }
      const auto [it, inserted] = link_.emplace(std::minmax(a, b), static_cast<int>(l));
      if (!inserted) {
        d_.error(s_.links[l].mark, "duplicate link between '" + s_.links[l].clouds[0] + "' and '" +
                                       s_.links[l].clouds[1] + "' (first at " +
                                       line_of(s_.links[static_cast<std::size_t>(it->second)].mark,
                                               s_.links[l].mark) +
                                       ")");
      }
    }
  }

  void collect_edges() {
    std::map<std::pair<int, int>, bool> missing_reported;
    for (std::size_t i = 0; i < s_.agents.size(); ++i) {
      if (duplicate_agent_[i]) {
        continue;  // its name means the first agent of that name
      }
      const std::string& self = s_.agents[i].name;
      std::vector<int> seen;
      for (const NameRef& entry : p_.agents[i].neighbors) {
        if (entry.name == self) {
          d_.error(entry.mark, "agent '" + self + "' lists itself as a neighbour");
          continue;
        }
        const auto it = agent_.find(entry.name);
        if (it == agent_.end()) {
          d_.error(entry.mark, "agent '" + self + "' has unknown neighbour '" + entry.name + "'" +
                                   did_you_mean(entry.name, agent_names_) +
                                   listing("agents", agent_names_));
          continue;
        }
        const int j = it->second;
        if (std::find(seen.begin(), seen.end(), j) != seen.end()) {
          d_.error(entry.mark, "agent '" + self + "' lists neighbour '" + entry.name + "' twice");
          continue;
        }
        seen.push_back(j);
        add_edge(static_cast<int>(i), j, entry.mark, missing_reported);
      }
    }
  }

  void add_edge(int i, int j, const SourceMark& mark,
                std::map<std::pair<int, int>, bool>& missing_reported) {
    const int ci = host_[static_cast<std::size_t>(i)];
    const int cj = host_[static_cast<std::size_t>(j)];
    // A duplicate cloud's name means the first cloud of that name, so its
    // delays cannot be told apart: reported already, nothing to check.
    if (ci < 0 || cj < 0 || duplicate_cloud_[static_cast<std::size_t>(ci)] ||
        duplicate_cloud_[static_cast<std::size_t>(cj)]) {
      return;
    }
    Edge e{i, j, mark, 0, false, {}, {}};
    if (ci == cj) {
      const CloudMarks& cloud = p_.clouds[static_cast<std::size_t>(ci)];
      e.delay = s_.clouds[static_cast<std::size_t>(ci)].intra_delay;
      e.delay_ok = cloud.intra_delay_ok;
      e.delay_mark = cloud.intra_delay;
      e.delay_name = "cloud '" + s_.clouds[static_cast<std::size_t>(ci)].name + "' intra_delay";
    } else {
      const auto link = link_.find(std::minmax(ci, cj));
      if (link == link_.end()) {
        if (!missing_reported[std::minmax(ci, cj)]) {
          missing_reported[std::minmax(ci, cj)] = true;
          const std::string& a = s_.clouds[static_cast<std::size_t>(ci)].name;
          const std::string& b = s_.clouds[static_cast<std::size_t>(cj)].name;
          d_.error(mark, "agents '" + agent_name(i) + "' (on cloud '" + a + "') and '" +
                             agent_name(j) + "' (on cloud '" + b +
                             "') are neighbours, but no link joins clouds '" + a + "' and '" + b +
                             "'; add {clouds: [" + a + ", " + b + "], delay: <steps>} to links");
        }
        return;
      }
      const auto l = static_cast<std::size_t>(link->second);
      e.delay = s_.links[l].delay;
      e.delay_ok = p_.links[l].delay_ok;
      e.delay_mark = p_.links[l].delay;
      e.delay_name =
          "the delay of link [" + s_.links[l].clouds[0] + ", " + s_.links[l].clouds[1] + "]";
    }
    edges_.push_back(std::move(e));
  }

  // Rows i needs from j's prediction: k + a_i + 1 onwards; j's prediction, sent
  // at k - c_ij, starts at (k - c_ij) + a_j + 1.
  void check_prediction_rows() {
    for (const Edge& e : edges_) {
      const auto i = static_cast<std::size_t>(e.i);
      const auto j = static_cast<std::size_t>(e.j);
      if (!e.delay_ok || !p_.agents[i].actuator_delay_ok || !p_.agents[j].actuator_delay_ok) {
        continue;
      }
      const int ai = effective_actuator_delay(i);
      const int aj = effective_actuator_delay(j);
      if (aj <= ai + e.delay) {
        continue;
      }
      const int needed = ai + 1;
      const int first = -e.delay + aj + 1;
      d_.error(e.mark, "controller '" + agent_name(e.i) + "' reads neighbour '" + agent_name(e.j) +
                           "''s prediction from step " + step(needed) +
                           " (a_i = " + std::to_string(ai) + "), but that prediction, sent at " +
                           step(-e.delay) + " (c_ij = " + std::to_string(e.delay) + ", " +
                           e.delay_name + ") with a_j = " + std::to_string(aj) +
                           ", starts at step " + step(first) + ": " +
                           missing_rows(needed, first - 1) +
                           "; need a_j <= a_i + c_ij (a is actuator_delay when "
                           "controller.prediction is true, 0 when false)");
    }
  }

  static std::string missing_rows(int from, int to) {
    return from == to ? "row " + step(from) + " is missing"
                      : "rows " + step(from) + " .. " + step(to) + " are missing";
  }

  int effective_actuator_delay(std::size_t agent) const {
    const Agent& a = s_.agents[agent];
    return a.controller.prediction ? a.actuator_delay : 0;
  }

  // Controllers that read each other's current-step predictions (c = 0 all
  // round a cycle) would each wait for the other within one step. Each strongly
  // connected set of zero-delay edges is reported once, with one of its cycles.
  void check_zero_delay_loops() {
    const std::size_t n = s_.agents.size();
    std::vector<std::vector<const Edge*>> zero(n);
    std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
    for (const Edge& e : edges_) {
      if (e.delay_ok && e.delay == 0) {
        zero[static_cast<std::size_t>(e.i)].push_back(&e);
        reach[static_cast<std::size_t>(e.i)][static_cast<std::size_t>(e.j)] = true;
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!reach[i][k]) {
          continue;
        }
        for (std::size_t j = 0; j < n; ++j) {
          if (reach[k][j]) {
            reach[i][j] = true;
          }
        }
      }
    }
    std::vector<bool> reported(n, false);
    for (std::size_t s = 0; s < n; ++s) {
      if (reported[s] || !reach[s][s]) {
        continue;
      }
      for (std::size_t v = 0; v < n; ++v) {
        if (reach[s][v] && reach[v][s]) {
          reported[v] = true;
        }
      }
      report_cycle(shortest_cycle(s, zero));
    }
  }

  // Breadth-first from s back to s over zero-delay edges.
  static std::vector<const Edge*> shortest_cycle(
      std::size_t s, const std::vector<std::vector<const Edge*>>& zero) {
    std::vector<const Edge*> via(zero.size(), nullptr);
    std::queue<std::size_t> frontier;
    frontier.push(s);
    while (!frontier.empty()) {
      const std::size_t u = frontier.front();
      frontier.pop();
      for (const Edge* e : zero[u]) {
        const auto v = static_cast<std::size_t>(e->j);
        if (v == s) {
          std::vector<const Edge*> cycle{e};
          for (std::size_t w = u; w != s; w = static_cast<std::size_t>(via[w]->i)) {
            cycle.push_back(via[w]);
          }
          std::reverse(cycle.begin(), cycle.end());
          return cycle;
        }
        if (via[v] == nullptr) {
          via[v] = e;
          frontier.push(v);
        }
      }
    }
    return {};
  }

  void report_cycle(const std::vector<const Edge*>& cycle) {
    if (cycle.empty()) {
      return;
    }
    std::string loop = agent_name(cycle.front()->i);
    std::vector<std::string> delays;
    for (const Edge* e : cycle) {
      loop += " -> " + agent_name(e->j);
      if (std::find(delays.begin(), delays.end(), e->delay_name) == delays.end()) {
        delays.push_back(e->delay_name);
      }
    }
    std::string sources;
    for (const std::string& name : delays) {
      sources += (sources.empty() ? "" : ", ") + name + " = 0";
    }
    d_.error(cycle.front()->delay_mark,
             "zero-delay loop " + loop +
                 ": these controllers read each other's predictions with "
                 "c = 0 on every edge (" +
                 sources +
                 "), so each would wait for the other within one step; every loop must carry at "
                 "least one step of delay; make one of these delays >= 1");
  }

  // devices.actuator_gateways: unique names, known agents, each agent on one
  // gateway, and (the list being given) every agent on some gateway.
  void check_gateways() {
    const std::vector<ActuatorGatewayConfig>& gateways = s_.devices.actuator_gateways;
    const std::vector<GatewayMarks>& marks = p_.devices.actuator_gateways;
    std::map<std::string, std::size_t, std::less<>> by_name;
    std::vector<int> gateway_of(s_.agents.size(), -1);
    std::vector<SourceMark> placed_at(s_.agents.size());
    for (std::size_t g = 0; g < gateways.size(); ++g) {
      const std::string label = gateway_label(g);
      if (marks[g].name_ok) {
        const auto [it, inserted] = by_name.emplace(gateways[g].name, g);
        if (!inserted) {
          d_.error(marks[g].name, "duplicate actuator gateway name '" + gateways[g].name +
                                      "' (first at " +
                                      line_of(marks[it->second].name, marks[g].name) + ")");
        }
      }
      for (const NameRef& entry : marks[g].agents) {
        const auto it = agent_.find(entry.name);
        if (it == agent_.end()) {
          d_.error(entry.mark, label + " lists unknown agent '" + entry.name + "'" +
                                   did_you_mean(entry.name, agent_names_) +
                                   listing("agents", agent_names_));
          continue;
        }
        const auto a = static_cast<std::size_t>(it->second);
        if (gateway_of[a] == static_cast<int>(g)) {
          d_.error(entry.mark, "agent '" + entry.name + "' is listed twice in " + label);
        } else if (gateway_of[a] >= 0) {
          d_.error(entry.mark, "agent '" + entry.name + "' is on two actuator gateways, " +
                                   gateway_label(static_cast<std::size_t>(gateway_of[a])) + " (" +
                                   line_of(placed_at[a], entry.mark) + ") and " + label +
                                   "; an agent's boards are driven by exactly one gateway");
        } else {
          gateway_of[a] = static_cast<int>(g);
          placed_at[a] = entry.mark;
        }
      }
    }
    if (!p_.devices.gateways_given) {
      return;  // one gateway per agent, named after it
    }
    std::vector<std::string_view> missing;
    for (std::size_t a = 0; a < s_.agents.size(); ++a) {
      if (gateway_of[a] < 0 && !duplicate_agent_[a]) {
        missing.push_back(s_.agents[a].name);
      }
    }
    if (!missing.empty()) {
      d_.error(
          p_.devices.gateways,
          "devices.actuator_gateways: " + std::string(missing.size() == 1 ? "agent " : "agents ") +
              join(missing) + (missing.size() == 1 ? " is" : " are") +
              " on no actuator gateway; when actuator_gateways is given, every agent must "
              "be listed in exactly one (omit it for one gateway per agent)");
    }
  }

  // network.impairments[].from and .to name agents, each at most once.
  void check_impairments() {
    for (const ImpairmentMarks& marks : p_.impairments) {
      for (const std::vector<NameRef>* names : {&marks.from, &marks.to}) {
        const char* key = names == &marks.from ? "from" : "to";
        std::vector<std::string_view> seen;
        for (const NameRef& entry : *names) {
          if (agent_.find(entry.name) == agent_.end()) {
            d_.error(entry.mark, "impairment '" + std::string(key) + "' names unknown agent '" +
                                     entry.name + "'" + did_you_mean(entry.name, agent_names_) +
                                     listing("agents", agent_names_));
          } else if (std::find(seen.begin(), seen.end(), entry.name) != seen.end()) {
            d_.error(entry.mark, "impairment '" + std::string(key) + "' names agent '" +
                                     entry.name + "' twice");
          }
          seen.emplace_back(entry.name);
        }
      }
    }
  }

  // "actuator gateway 'gw-a'", or by position when its name is unusable.
  std::string gateway_label(std::size_t g) const {
    return p_.devices.actuator_gateways[g].name_ok
               ? "actuator gateway '" + s_.devices.actuator_gateways[g].name + "'"
               : "actuator gateway #" + std::to_string(g + 1);
  }

  const std::string& agent_name(int i) const { return s_.agents[static_cast<std::size_t>(i)].name; }

  const ParsedScenario& p_;
  const Scenario& s_;
  Diagnostics& d_;
  std::map<std::string, int, std::less<>> agent_;
  std::map<std::string, int, std::less<>> cloud_;
  std::vector<std::string_view> agent_names_;
  std::vector<std::string_view> cloud_names_;
  std::vector<bool> duplicate_agent_;  // a later agent with an earlier one's name
  std::vector<bool> duplicate_cloud_;
  std::vector<int> host_;                    // cloud of each agent, -1 if none
  std::map<std::pair<int, int>, int> link_;  // (low, high) cloud indices -> link
  std::vector<Edge> edges_;
};

}  // namespace

void validate_scenario(const ParsedScenario& parsed, Diagnostics& diagnostics) {
  Validator(parsed, diagnostics).run();
}

}  // namespace smcpc::config::detail
