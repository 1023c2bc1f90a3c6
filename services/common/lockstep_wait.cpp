#include "lockstep_wait.hpp"

#include <spdlog/spdlog.h>

#include "stop_signal.hpp"

namespace smcpc::service {
namespace {

// Who publishes a sample of `kind` about `agent` in this topology.
std::string publisher(const runtime::Topology& t, bus::Topic kind, bus::AgentId agent) {
  using bus::Topic;
  using runtime::ProcessKind;
  const ProcessKind source = kind == Topic::pose    ? ProcessKind::sensor_gateway
                             : kind == Topic::truth ? ProcessKind::plant
                                                    : ProcessKind::cloud_node;
  for (const auto& p : t.processes) {
    if (p.kind != source) continue;
    if (source != ProcessKind::cloud_node) return p.id;
    for (int a : p.agents) {
      if (static_cast<bus::AgentId>(a) == agent) return p.id;
    }
  }
  return "no process";
}

}  // namespace

bool await_until(const std::string& who, bus::Step k, double report_every_s,
                 const std::function<bool()>& ready, const std::function<void()>& block,
                 const std::function<std::string()>& missing) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next_report = start + std::chrono::duration<double>(report_every_s);
  while (!ready()) {
    if (stop_requested()) return false;
    block();
    const auto now = Clock::now();
    if (now >= next_report) {
      spdlog::warn("{}: step {}: waiting {:.1f} s for {}", who, k,
                   std::chrono::duration<double>(now - start).count(), missing());
      next_report = now + std::chrono::duration<double>(report_every_s);
    }
  }
  return true;
}

bool await_samples(RunMember& member, bus::Step k, std::span<const Need> needs,
                   const std::function<void()>& idle) {
  auto& bus = member.bus();
  const auto& scenario_agents = member.topology();
  auto met = [&](const Need& n) { return bus.complete_through(n.kind, n.agent) >= n.step; };
  auto ready = [&] {
    bus.drain();
    for (const auto& n : needs) {
      if (!met(n)) return false;
    }
    return true;
  };
  auto block = [&] {
    bus.wait_for_arrival(std::chrono::milliseconds(idle ? 2 : 50));
    if (idle) idle();
    member.report(k - 1, bus::StatusSample::State::running);
  };
  auto missing = [&] {
    std::string out;
    for (const auto& n : needs) {
      if (met(n)) continue;
      out += fmt::format("{}{} of agent {} step {} (from {})", out.empty() ? "" : "; ",
                         bus::topic_key(n.kind), n.agent, n.step,
                         publisher(scenario_agents, n.kind, n.agent));
    }
    return out;
  };
  return await_until(member.self().id, k, member.scenario().launch.wait_report, ready, block,
                     missing);
}

}  // namespace smcpc::service
