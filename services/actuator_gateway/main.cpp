// smcpc-actuator-gateway: the USR-C322 stand-in for one or more boards
// (--agent, repeatable). Takes its agents' command sequences from the bus,
// applies the element for the current step (holding the freshest sequence
// when one is late or lost, closing every valve after
// devices.fail_safe_steps steps without a newer one), allocates it to valve
// pulses and sends a valve frame per agent per step to the boards' address,
// devices.plant, over UDP (runtime::ActuatorGatewayCore has the rules).

#include <spdlog/spdlog.h>

#include <optional>
#include <stdexcept>

#include "daemon.hpp"
#include "daemon_args.hpp"
#include "device_keys.hpp"
#include "device_service.hpp"
#include "lockstep_wait.hpp"
#include "run_member.hpp"
#include "scenario_loading.hpp"
#include "smcpc/devices/udp_socket.hpp"
#include "smcpc/runtime/actuator_gateway_core.hpp"
#include "smcpc/runtime/command_links.hpp"
#include "smcpc/runtime/device_config.hpp"
#include "smcpc/runtime/ideal_gateway_core.hpp"
#include "stop_signal.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-actuator-gateway";
constexpr const char* kDescription =
    "Drives the boards of one gateway of devices.actuator_gateways (--gateway; one per\n"
    "agent, named after it, when there is none) or of the named agents: command\n"
    "samples in (transport.vendor, or launch.vendors.NAME), one frame per agent per\n"
    "step out to its board (agents[*].board, else devices.plant; UDP): a valve frame\n"
    "(plant.model table) or the commanded wrench (discrete). lockstep: waits for every\n"
    "peer of the run, then sends step k once its commands are in. realtime: step k at\n"
    "--epoch E + kT + T/4 (E: wall-clock s since 1970, shared by every process of a\n"
    "run; default: its start), until timing.duration, --seconds or SIGINT/SIGTERM;\n"
    "--await-peers waits for the peers first and, without --epoch, takes the plant's\n"
    "epoch. --stats FILE: counters as JSON at exit.";

// The agents of --gateway NAME (a process of the topology), or the --agent
// names; and the process's name: the gateway's, or the one gateway of the
// topology that has exactly those agents, or the names joined by '+'.
struct Chosen {
  std::vector<runtime::GatewayAgent> agents;
  std::string name;
  bool in_topology = false;
};

Chosen choose(const config::Scenario& scenario, const service::DaemonArgs& args) {
  const auto all = runtime::gateway_agents(scenario, runtime::thruster_layout(scenario));
  const auto topology = runtime::plan_topology(scenario);
  Chosen c;
  std::vector<int> indices;
  if (args.gateway) {
    if (!args.agents.empty())
      throw std::invalid_argument("give --gateway NAME or --agent, not both");
    const auto* p = topology.find(runtime::ProcessKind::actuator_gateway, *args.gateway);
    if (p == nullptr) {
      std::string known;
      for (const auto& q : topology.processes) {
        if (q.kind == runtime::ProcessKind::actuator_gateway)
          known += (known.empty() ? "" : ", ") + q.name;
      }
      throw std::invalid_argument("--gateway " + *args.gateway + ": no such actuator gateway in " +
                                  scenario.source + " (it has " + known + ")");
    }
    indices = p->agents;
  } else {
    if (args.agents.empty())
      throw std::invalid_argument("give the boards to drive: --gateway NAME or --agent NAME");
    for (const auto& name : args.agents) {
      const int i = scenario.agent_index(name);
      if (i < 0) {
        std::string known;
        for (const auto& a : scenario.agents) known += (known.empty() ? "" : ", ") + a.name;
        std::string what = "--agent " + name;
        what += ": no such agent in " + scenario.source + " (it has " + known + ")";
        throw std::invalid_argument(what);
      }
      indices.push_back(i);
    }
  }
  for (int i : indices) c.agents.push_back(all[static_cast<std::size_t>(i)]);
  for (const auto& p : topology.processes) {
    if (p.kind == runtime::ProcessKind::actuator_gateway && p.agents == indices) {
      c.name = p.name;
      c.in_topology = true;
    }
  }
  if (!c.in_topology) {
    for (const auto& name : args.agents) c.name += (c.name.empty() ? "" : "+") + name;
  }
  return c;
}

// The actuator gateway's phases (daemon.hpp): command samples in, one frame
// per agent per step out to its board.
class ActuatorGateway final : public service::Daemon {
 public:
  ActuatorGateway(const config::Scenario& scenario, service::RunMember& member,
                  std::vector<runtime::GatewayAgent> agents);

  // Lockstep: the frames of step k - 1 acked first (a frame sent before the
  // one before it was acked would replace it, and a lost one would never be
  // resent), then the samples step k needs.
  bool await(bus::Step k) override {
    const bool acked = service::await_until(
        member_.self().id, k, scenario_.launch.wait_report,
        [&] { return link_->outstanding() == 0; },
        [&] { link_->pump(std::chrono::milliseconds(2)); },
        [&] {
          return std::to_string(link_->outstanding()) +
                 " frame(s) of the step before unacknowledged by the boards";
        });
    if (!acked) return false;
    needs_at(k);
    return service::await_samples(member_, k, needs_,
                                  [&] { link_->pump(std::chrono::nanoseconds::zero()); });
  }
  void take_input(service::StepClock::Clock::duration d) override {
    link_->pump(d);
    member_.bus().drain();
  }
  void step(bus::Step k) override {
    // One frame per agent, in construction order.
    if (valves_) {
      const auto outputs = valves_->step(k);
      for (std::size_t i = 0; i < outputs.size(); ++i) link_->send(outputs[i].frame, boards_[i]);
    } else {
      const auto frames = ideal_->step(k);
      for (std::size_t i = 0; i < frames.size(); ++i) link_->send(frames[i], boards_[i]);
    }
  }
  void before_stop(bool lockstep) override { service::settle_link(*link_, lockstep); }
  void finish(const service::StepsRun& run, const service::StepClock& clock,
              const std::optional<std::string>& stats) override;

 private:
  // Lockstep: step k needs each agent's command for step k (computed a_i
  // steps before; none before a_i), or with network.impairments the newest
  // one usable by k (none when it is lost), and, table, its pose of k (see
  // the constructor).
  void needs_at(bus::Step k) {
    needs_.clear();
    for (const auto& a : agents_) {
      const auto id = static_cast<bus::AgentId>(a.agent);
      if (const auto j = command_links_.due(id, k)) needs_.push_back({bus::Topic::command, id, *j});
      if (valves_) needs_.push_back({bus::Topic::pose, id, k});
    }
  }
  void write_agent(runtime::JsonWriter& json, const runtime::GatewayAgent& a) const;

  const config::Scenario& scenario_;
  service::RunMember& member_;
  std::vector<runtime::GatewayAgent> agents_;
  // plant.model table: valve boards (allocation, pulses, fail-safe);
  // discrete: the ideal actuator, the commanded wrench as it is.
  std::optional<runtime::ActuatorGatewayCore> valves_;
  std::optional<runtime::IdealActuatorGatewayCore> ideal_;
  std::vector<devices::Ipv4Endpoint> boards_;
  std::optional<devices::FrameLink> link_;
  std::vector<service::Need> needs_;
  runtime::CommandLinks command_links_;
};

ActuatorGateway::ActuatorGateway(const config::Scenario& scenario, service::RunMember& member,
                                 std::vector<runtime::GatewayAgent> agents)
    : scenario_(scenario), member_(member), agents_(std::move(agents)), command_links_(scenario) {
  const bool lockstep = scenario.timing.clock == config::Clock::lockstep;
  if (scenario.plant.model == config::PlantModel::table) {
    valves_.emplace(agents_, runtime::gateway_options(scenario));
  } else {
    std::vector<bus::AgentId> ids;
    for (const auto& a : agents_) ids.push_back(static_cast<bus::AgentId>(a.agent));
    ideal_.emplace(std::move(ids));
  }
  // An agent's first command is stamped a_i (computed at step 0); the
  // partition of a cloud also brings the commands of its other agents.
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    member.bus().expect_from(bus::Topic::command, static_cast<bus::AgentId>(i),
                             scenario.agents[i].actuator_delay);
  }
  // Handlers run on this thread (QueuedBus::drain()).
  member.bus().subscribe(bus::Handler<bus::CommandSample>([this](const bus::CommandSample& c) {
    const auto release = command_links_.release(c);  // network.impairments
    if (!release) return;
    if (valves_) {
      valves_->on_command(c, *release);
    } else if (ideal_->serves(c.agent)) {
      ideal_->on_command(c, *release);
    }
  }));
  // Poses: the valves' allocation needs the attitude, so with plant.model
  // table step k also waits for the pose of k in lockstep; that also keeps
  // a frame from reaching a board (which keeps only its newest) before the
  // plant has advanced the step before it. The ideal board (discrete) keeps
  // a frame per step, so its gateway runs ahead by the loop's delays.
  if (valves_) {
    member.bus().subscribe(
        bus::Handler<bus::PoseSample>([this](const bus::PoseSample& p) { valves_->on_pose(p); }));
  }
  devices::FrameLinkOptions link_options;
  link_options.name = "actuator_gateway.link";
  for (const auto& a : agents_) link_options.agents.push_back(static_cast<std::uint16_t>(a.agent));
  link_options.takes = {};  // it only sends; acks are taken (lockstep)
  link_options.keys = service::device_keys(scenario);
  link_options.reliable = lockstep;
  link_options.max_resends = service::max_resends(scenario);
  link_options.resend_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(scenario.devices.resend_timeout));
  // Each agent's board: its own address (agents[*].board, a real board) or
  // the simulated table's (devices.plant).
  bool local = true;
  for (const auto& a : agents_) {
    const auto& agent = scenario.agents[static_cast<std::size_t>(a.agent)];
    const config::UdpEndpoint& board = agent.board ? *agent.board : scenario.devices.plant;
    boards_.push_back(service::endpoint(board));
    local = local && board.host.rfind("127.", 0) == 0;
  }
  // An ephemeral port, where the boards answer (acks, lockstep): on loopback
  // when every board is on loopback, else on every interface, so that a
  // board may be on another host.
  link_.emplace(devices::UdpSocket::bind(local ? scenario.devices.plant.host : "0.0.0.0", 0),
                link_options, [](const devices::Frame&, const devices::Ipv4Endpoint&) {});
  std::string names;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    names +=
        (names.empty() ? "" : ", ") + agents_[i].name + " at " + devices::to_string(boards_[i]);
  }
  spdlog::info("actuator_gateway: listening on {}, valve frames to the boards of {}",
               devices::to_string(link_->local_endpoint()), names);
}

void ActuatorGateway::write_agent(runtime::JsonWriter& json, const runtime::GatewayAgent& a) const {
  json.key(a.name).begin_object();
  json.field("commands_lost", command_links_.lost(static_cast<bus::AgentId>(a.agent)));
  if (ideal_) {
    const auto& c = ideal_->counters(static_cast<bus::AgentId>(a.agent));
    json.field("commands_queued", static_cast<long long>(c.queued));
    json.field("commands_duplicate", static_cast<long long>(c.duplicates));
    json.field("commands_stale", static_cast<long long>(c.stale));
    json.field("wrench_frames", static_cast<long long>(c.frames));
    json.field("waiting_steps", static_cast<long long>(c.waiting_steps));
    json.field("unsendable_frames", static_cast<long long>(c.unsendable_frames));
    json.end_object();
    return;
  }
  const auto& c = valves_->counters(a.agent);
  json.field("state", runtime::gateway_state_name(valves_->state(a.agent)));
  json.field("commands_accepted", static_cast<long long>(c.accepted));
  json.field("commands_rejected", static_cast<long long>(c.rejected_total()));
  json.field("fresh_steps", static_cast<long long>(c.fresh_steps));
  json.field("holding_steps", static_cast<long long>(c.holding_steps));
  json.field("fail_safe_steps", static_cast<long long>(c.fail_safe_steps));
  json.field("waiting_steps", static_cast<long long>(c.waiting_steps));
  // Steps whose wrench was out of the valves' reach (saturation rule).
  json.field("saturated_steps", static_cast<long long>(c.saturated_steps));
  json.end_object();
}

void ActuatorGateway::finish(const service::StepsRun& run, const service::StepClock& clock,
                             const std::optional<std::string>& stats) {
  link_->receiver().log_pending();
  spdlog::info("actuator_gateway: stopped after {} steps ({}), {} datagrams dropped", run.ran,
               run.reason, link_->receiver().total());
  service::write_stats(stats, kProgram, run.ran, run.reason, *link_,
                       [&](runtime::JsonWriter& json) {
                         clock.write_json(json);
                         member_.write_clock_json(json);
                         member_.write_dds_json(json);
                         json.key("agents").begin_object();
                         for (const auto& a : agents_) write_agent(json, a);
                         json.end_object();
                       });
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return service::kExitUsage;
  const bool lockstep = scenario->timing.clock == config::Clock::lockstep;
  const Chosen chosen = choose(*scenario, args);
  if ((lockstep || args.await_peers) && !chosen.in_topology) {
    throw std::invalid_argument(
        "these boards are not one actuator gateway of the topology of " + scenario->source +
        " (devices.actuator_gateways), so there is no run for them to wait for; name one with "
        "--gateway NAME");
  }
  service::RunMember member(*scenario, runtime::ProcessKind::actuator_gateway, chosen.name,
                            kProgram, !chosen.in_topology);
  ActuatorGateway gateway(*scenario, member, chosen.agents);
  return service::run_daemon(member, gateway, args);
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(argc, argv, kProgram, kDescription,
                              {"--set", "--agent", "--gateway", "--stats", "--seconds", "--epoch",
                               "--await-peers", "--clock-skew"},
                              run);
}
