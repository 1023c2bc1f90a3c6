// smcpc-actuator-gateway: the USR-C322 stand-in for one or more boards
// (--agent, repeatable). Takes its agents' command sequences from the bus,
// applies the element for the current step (holding the freshest sequence
// when one is late or lost, closing every valve after
// devices.fail_safe_steps steps without a newer one), allocates it to valve
// pulses and sends a valve frame per agent per step to the boards' address,
// devices.plant, over UDP (runtime::ActuatorGatewayCore has the rules).

#include <spdlog/spdlog.h>

#include <mutex>
#include <stdexcept>

#include "daemon_args.hpp"
#include "device_service.hpp"
#include "scenario_loading.hpp"
#include "smcpc/devices/udp_socket.hpp"
#include "smcpc/runtime/actuator_gateway_core.hpp"
#include "smcpc/runtime/device_config.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-actuator-gateway";
constexpr const char* kUsage =
    "usage: smcpc-actuator-gateway --config FILE --agent NAME [--agent NAME]...\n"
    "                              [--set key=value]... [--stats FILE] [--seconds S] [--epoch "
    "E]\n\n"
    "Drives the valve boards of the named agents: command samples in (transport.vendor),\n"
    "one valve frame per agent per step out to devices.plant (UDP). Realtime: step k is\n"
    "sent at kT + T/4 from its start, until timing.duration, --seconds or SIGINT/SIGTERM.\n"
    "--stats FILE: counters as JSON at exit. --epoch E: step 0 at wall-clock E [s since\n"
    "1970], shared by every process of a run.\n\n"
    "exit codes: 0 ran and stopped cleanly, 1 failed, 2 usage or configuration error\n";

std::vector<runtime::GatewayAgent> chosen_agents(const config::Scenario& scenario,
                                                 const std::vector<std::string>& names) {
  if (names.empty()) throw std::invalid_argument("give the boards to drive: --agent NAME");
  const auto all = runtime::gateway_agents(scenario, runtime::thruster_layout(scenario));
  std::vector<runtime::GatewayAgent> chosen;
  for (const auto& name : names) {
    const int i = scenario.agent_index(name);
    if (i < 0) {
      std::string known;
      for (const auto& a : scenario.agents) known += (known.empty() ? "" : ", ") + a.name;
      throw std::invalid_argument("--agent " + name + ": no such agent in " + scenario.source +
                                  " (it has " + known + ")");
    }
    chosen.push_back(all[static_cast<std::size_t>(i)]);
  }
  return chosen;
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return 2;
  const auto agents = chosen_agents(*scenario, args.agents);
  runtime::ActuatorGatewayCore gateway(agents, runtime::gateway_options(*scenario));
  // Commands and poses arrive on the bus's delivery thread; the core is
  // single-threaded. Declared before the bus so that the bus, and with it
  // every delivery thread, is gone before the core and its lock.
  std::mutex core;
  auto bus = service::device_bus(*scenario, kProgram);
  bus->subscribe(runtime::Handler<runtime::CommandSample>([&](const runtime::CommandSample& c) {
    const std::lock_guard<std::mutex> lock(core);
    gateway.on_command(c);
  }));
  bus->subscribe(runtime::Handler<runtime::PoseSample>([&](const runtime::PoseSample& p) {
    const std::lock_guard<std::mutex> lock(core);
    gateway.on_pose(p);
  }));
  devices::FrameLinkOptions link_options;
  link_options.name = "actuator_gateway.link";
  for (const auto& a : agents) link_options.agents.push_back(static_cast<std::uint16_t>(a.agent));
  link_options.takes = {};  // it only sends; acks are taken (lockstep)
  link_options.reliable = false;
  // Each agent's board: its own address (agents[*].board, a real board) or
  // the simulated table's (devices.plant).
  std::vector<devices::Ipv4Endpoint> boards;
  bool local = true;
  for (const auto& a : agents) {
    const auto& agent = scenario->agents[static_cast<std::size_t>(a.agent)];
    const config::UdpEndpoint& board = agent.board ? *agent.board : scenario->devices.plant;
    boards.push_back(service::endpoint(board));
    local = local && board.host.rfind("127.", 0) == 0;
  }
  // An ephemeral port, where the boards answer (acks, lockstep): on loopback
  // when every board is on loopback, else on every interface, so that a
  // board may be on another host.
  devices::FrameLink link(
      devices::UdpSocket::bind(local ? scenario->devices.plant.host : "0.0.0.0", 0), link_options,
      [](const devices::Frame&, const devices::Ipv4Endpoint&) {});
  std::string names;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    names += (names.empty() ? "" : ", ") + agents[i].name + " at " + devices::to_string(boards[i]);
  }
  spdlog::info("actuator_gateway: listening on {}, valve frames to the boards of {}",
               devices::to_string(link.local_endpoint()), names);

  service::StepClock clock(scenario->timing.sample_time, 0.25, args.epoch, args.seconds);
  const long steps = scenario->timing.steps();
  long ran = 0;
  std::string reason = "the scenario ended";
  for (runtime::Step k = 0; k < steps; ++k) {
    if (!clock.wait_for_step(k, link)) {
      reason = clock.stop_reason();
      break;
    }
    {
      const std::lock_guard<std::mutex> lock(core);
      const auto outputs = gateway.step(k);  // one per agent, in construction order
      for (std::size_t i = 0; i < outputs.size(); ++i) link.send(outputs[i].frame, boards[i]);
    }
    ++ran;
  }
  link.receiver().log_pending();
  spdlog::info("actuator_gateway: stopped after {} steps ({}), {} datagrams dropped", ran, reason,
               link.receiver().total());
  service::write_stats(args.stats, kProgram, ran, reason, link, [&](runtime::JsonWriter& json) {
    json.key("agents").begin_object();
    const std::lock_guard<std::mutex> lock(core);
    for (const auto& a : agents) {
      const auto& c = gateway.counters(a.agent);
      json.key(a.name).begin_object();
      json.field("state", runtime::gateway_state_name(gateway.state(a.agent)));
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
    json.end_object();
  });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(argc, argv, kProgram, kUsage,
                              {"--set", "--agent", "--stats", "--seconds", "--epoch"}, run);
}
