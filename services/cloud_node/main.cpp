// smcpc-cloud-node: one cloud node of the topology (--node NAME, a cloud of
// the scenario). Hosts the controllers of every agent the YAML places on it,
// in one process with one DDS participant: each takes its agent's pose
// samples and its neighbours' predictions through its delay lines (s_i, and
// c_ij = d on this node or n across nodes), runs the control core, and
// publishes its command sequence and its predicted outputs.
//
// lockstep: a controller computes step k once every sample it can release
// by k is there (its pose of step k - s_i, each neighbour's prediction of
// step k - c_ij); controllers on this node step in the zero-delay order.
// realtime: every controller steps at epoch + kT + 3T/4 with what arrived.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <thread>

#include "daemon_args.hpp"
#include "device_service.hpp"
#include "link_latency.hpp"
#include "lockstep_wait.hpp"
#include "run_member.hpp"
#include "scenario_loading.hpp"
#include "smcpc/runtime/controller_component.hpp"
#include "stop_signal.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-cloud-node";
constexpr const char* kUsage =
    "usage: smcpc-cloud-node --config FILE --node CLOUD [--set key=value]... [--stats FILE]\n"
    "                        [--seconds S] [--epoch E] [--await-peers]\n\n"
    "Hosts the controllers of every agent of clouds[CLOUD] (one DDS participant):\n"
    "pose and prediction samples in, command and prediction samples out, over\n"
    "launch.vendors.CLOUD or transport.vendor. lockstep: waits until every peer of the\n"
    "run has matched, then computes each step as soon as its inputs are there.\n"
    "realtime: each step at --epoch E + kT + 3T/4 (E: wall-clock s since 1970, shared\n"
    "by every process of a run; default: its start) with what has arrived;\n"
    "--await-peers waits for the peers first and, without --epoch, takes the plant's\n"
    "epoch. --stats FILE: counters as JSON at exit.\n\n"
    "exit codes: 0 ran and stopped cleanly, 1 failed, 2 usage or configuration error\n";

struct Hosted {
  runtime::AgentPlan plan;
  std::unique_ptr<runtime::ControllerComponent> controller;
  std::vector<service::Need> needs;         // for the current step (lockstep)
  std::string pose_link;                    // link names for LinkLatency, made once
  std::vector<std::string> neighbor_links;  // parallel to plan.neighbors
  long cooperation_waiting = 0;
  long rows_missing = 0;
};

// Steps controller `h` and counts the steps it ran without cooperation.
void step_hosted(Hosted& h, runtime::Step k) {
  const auto status = h.controller->step(k);
  h.cooperation_waiting += status == control::StepStatus::cooperation_waiting ? 1 : 0;
  h.rows_missing += status == control::StepStatus::neighbor_rows_missing ? 1 : 0;
}

// What controller `h` can release at step k: its pose of step k - s_i and
// every neighbour's prediction of step k - c_ij (nothing before step 0).
void needs_at(Hosted& h, runtime::Step k) {
  h.needs.clear();
  const auto self = static_cast<runtime::AgentId>(h.plan.index);
  if (k - h.plan.s >= 0) h.needs.push_back({runtime::SampleKind::pose, self, k - h.plan.s});
  for (const auto& n : h.plan.neighbors) {
    if (k - n.delay >= 0) {
      h.needs.push_back(
          {runtime::SampleKind::prediction, static_cast<runtime::AgentId>(n.agent), k - n.delay});
    }
  }
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return 2;
  if (!args.node) throw std::invalid_argument("name the cloud to host: --node CLOUD");
  service::RunMember member(*scenario, runtime::ProcessKind::cloud_node, *args.node, kProgram);
  const auto& self = member.self();
  auto log = spdlog::default_logger()->clone(self.id);

  const auto plans = runtime::plan_agents(*scenario);
  std::vector<Hosted> hosted;
  for (int i : runtime::controller_order(plans)) {
    if (std::find(self.agents.begin(), self.agents.end(), i) == self.agents.end()) continue;
    Hosted h;
    h.plan = plans[static_cast<std::size_t>(i)];
    h.controller = std::make_unique<runtime::ControllerComponent>(h.plan, member.bus());
    h.pose_link = "pose " + h.plan.name + " <- sensor-gateway";
    for (const auto& n : h.plan.neighbors) {
      h.neighbor_links.push_back("prediction " + h.plan.name + " <- " +
                                 scenario->agents[static_cast<std::size_t>(n.agent)].name);
    }
    hosted.push_back(std::move(h));
  }
  std::string names;
  for (const auto& h : hosted) names += (names.empty() ? "" : ", ") + h.plan.name;
  log->info("hosting {} controller(s): {} over {}", hosted.size(), names, member.vendor());
  const bool lockstep = scenario->timing.clock == config::Clock::lockstep;
  if (!member.start(args.await_peers, args.epoch)) return 0;

  const long steps = scenario->timing.steps();
  std::optional<service::StepClock> clock;
  if (!lockstep) clock.emplace(scenario->timing.sample_time, 0.75, member.epoch(), args.seconds);
  // Realtime: the latency of every link into this node against its budget
  // (link_latency.hpp). Senders tick at T/2 (sensor gateway) and 3T/4
  // (cloud nodes); this node releases at 3T/4 of step j + delay.
  service::LinkLatency latency;
  if (clock) {
    const double T = scenario->timing.sample_time;
    auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
    member.bus().subscribe(
        runtime::Handler<runtime::PoseSample>([&, T](const runtime::PoseSample& p) {
          for (const auto& h : hosted) {
            if (static_cast<runtime::AgentId>(h.plan.index) != p.agent) continue;
            const auto tick = clock->tick(p.step, 0.5);
            const double took_s = seconds(member.bus().arrival_time() - tick);
            if (latency.add(h.pose_link, took_s, (h.plan.s + 0.25) * T, clock->unix_time(tick))) {
              member.count_late_sample();
            }
          }
        }));
    member.bus().subscribe(
        runtime::Handler<runtime::PredictionSample>([&, T](const runtime::PredictionSample& p) {
          for (const auto& h : hosted) {
            for (std::size_t i = 0; i < h.plan.neighbors.size(); ++i) {
              const auto& n = h.plan.neighbors[i];
              if (static_cast<runtime::AgentId>(n.agent) != p.agent) continue;
              const auto tick = clock->tick(p.step, 0.75);
              const double took_s = seconds(member.bus().arrival_time() - tick);
              if (latency.add(h.neighbor_links[i], took_s, n.delay * T, clock->unix_time(tick))) {
                member.count_late_sample();
              }
            }
          }
        }));
  }
  std::string reason = "the scenario ended";
  long done = 0;
  const auto started = std::chrono::steady_clock::now();
  const runtime::Step first = lockstep ? 0 : clock->first_step();
  if (first > 0) log->info("joining the run at step {}", first);
  for (runtime::Step k = first; k < steps; ++k) {
    if (lockstep) {
      bool go = true;
      for (auto& h : hosted) {
        needs_at(h, k);
        if (!service::await_samples(member, k, h.needs)) {
          go = false;
          break;
        }
        step_hosted(h, k);
      }
      if (!go) {
        reason = service::stop_reason();
        break;
      }
      if (args.seconds && std::chrono::steady_clock::now() - started >
                              std::chrono::duration<double>(*args.seconds)) {
        reason = "--seconds";
        break;
      }
    } else {
      if (!clock->wait_for_step(k, member.bus())) {
        reason = clock->stop_reason();
        break;
      }
      for (auto& h : hosted) step_hosted(h, k);  // wait_for_step drained the bus
    }
    ++done;
    if (clock) {
      member.set_deadline_misses(clock->deadline_misses());
      member.set_latency(latency.newest());
    }
    member.report(k, runtime::StatusSample::State::running);
  }
  member.report(done - 1, runtime::StatusSample::State::stopping, true);
  member.flush();
  for (const auto& h : hosted) {
    log->info(
        "agent {}: {} steps, {} without cooperation (first predictions), {} with rows missing",
        h.plan.name, done, h.cooperation_waiting, h.rows_missing);
  }
  log->info("stopped after {} steps ({})", done, reason);
  if (args.stats) {
    service::write_json_stats(*args.stats, kProgram, done, reason, [&](runtime::JsonWriter& json) {
      json.field("vendor", member.vendor());
      if (clock) {
        clock->write_json(json);
      } else {
        json.field("deadline_misses", 0L);
      }
      json.field("late_samples", latency.late());
      latency.write(json);
      json.field("dropped_samples", static_cast<long>(member.dds().drops().total()));
      json.key("agents").begin_object();
      for (const auto& h : hosted) {
        json.key(h.plan.name).begin_object();
        json.field("cooperation_waiting", h.cooperation_waiting);
        json.field("neighbor_rows_missing", h.rows_missing);
        json.end_object();
      }
      json.end_object();
    });
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(
      argc, argv, kProgram, kUsage,
      {"--node", "--set", "--stats", "--seconds", "--epoch", "--await-peers"}, run);
}
