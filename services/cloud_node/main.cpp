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

#include "daemon.hpp"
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
constexpr const char* kDescription =
    "Hosts the controllers of every agent of clouds[CLOUD] (one DDS participant):\n"
    "pose and prediction samples in, command and prediction samples out, over\n"
    "launch.vendors.CLOUD or transport.vendor. lockstep: waits until every peer of the\n"
    "run has matched, then computes each step as soon as its inputs are there.\n"
    "realtime: each step at --epoch E + kT + 3T/4 (E: wall-clock s since 1970, shared\n"
    "by every process of a run; default: its start) with what has arrived;\n"
    "--await-peers waits for the peers first and, without --epoch, takes the plant's\n"
    "epoch. --stats FILE: counters as JSON at exit.";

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
void step_hosted(Hosted& h, bus::Step k) {
  const auto status = h.controller->step(k);
  h.cooperation_waiting += status == control::StepStatus::cooperation_waiting ? 1 : 0;
  h.rows_missing += status == control::StepStatus::neighbor_rows_missing ? 1 : 0;
}

// What controller `h` will use at step k: its pose of step k - s_i and every
// neighbour's prediction of step k - c_ij (nothing before step 0), or with
// network.impairments the newest of each that is not lost and usable by k.
// A need is met once every sample up to the one due has come in.
void needs_at(Hosted& h, bus::Step k) {
  h.needs.clear();
  const auto self = static_cast<bus::AgentId>(h.plan.index);
  if (const auto j = h.controller->pose_due(k)) h.needs.push_back({bus::Topic::pose, self, *j});
  for (std::size_t n = 0; n < h.plan.neighbors.size(); ++n) {
    if (const auto j = h.controller->prediction_due(k, n)) {
      const auto agent = static_cast<bus::AgentId>(h.plan.neighbors[n].agent);
      h.needs.push_back({bus::Topic::prediction, agent, *j});
    }
  }
}

// The cloud node's phases (daemon.hpp): every hosted controller steps in
// the zero-delay order.
class CloudNode final : public service::Daemon {
 public:
  CloudNode(const config::Scenario& scenario, service::RunMember& member);

  void clock_started(const service::StepClock& clock, bool lockstep) override {
    if (!lockstep) measure_latency(clock);
  }
  // Lockstep: each controller steps as soon as its own inputs are in, so
  // that a controller later in the zero-delay order sees the predictions
  // of the ones before it on this node.
  bool await(bus::Step k) override {
    for (auto& h : hosted_) {
      needs_at(h, k);
      if (!service::await_samples(member_, k, h.needs)) return false;
      step_hosted(h, k);
    }
    return true;
  }
  void take_input(service::StepClock::Clock::duration d) override {
    if (d > service::StepClock::Clock::duration::zero()) member_.bus().wait_for_arrival(d);
    member_.bus().drain();
  }
  void step(bus::Step k) override {
    // Lockstep: await() stepped each controller once its inputs were in.
    if (!lockstep_) {
      for (auto& h : hosted_) step_hosted(h, k);
      member_.set_latency(latency_.newest());
    }
  }
  void finish(const service::StepsRun& run, const service::StepClock& clock,
              const std::optional<std::string>& stats) override;

 private:
  // Realtime: the latency of every link into this node against its budget
  // (link_latency.hpp), measured against `clock`.
  void measure_latency(const service::StepClock& clock);

  const config::Scenario& scenario_;
  service::RunMember& member_;
  bool lockstep_;
  std::vector<Hosted> hosted_;
  service::LinkLatency latency_;
};

CloudNode::CloudNode(const config::Scenario& scenario, service::RunMember& member)
    : scenario_(scenario),
      member_(member),
      lockstep_(scenario.timing.clock == config::Clock::lockstep) {
  const auto& self = member.self();
  const auto plans = runtime::plan_agents(scenario);
  for (int i : runtime::controller_order(plans)) {
    if (std::find(self.agents.begin(), self.agents.end(), i) == self.agents.end()) continue;
    Hosted h;
    h.plan = plans[static_cast<std::size_t>(i)];
    h.controller = std::make_unique<runtime::ControllerComponent>(h.plan, member.bus());
    h.pose_link = "pose " + h.plan.name + " <- sensor-gateway";
    for (const auto& n : h.plan.neighbors) {
      h.neighbor_links.push_back("prediction " + h.plan.name + " <- " +
                                 scenario.agents[static_cast<std::size_t>(n.agent)].name);
    }
    hosted_.push_back(std::move(h));
  }
  std::string names;
  for (const auto& h : hosted_) names += (names.empty() ? "" : ", ") + h.plan.name;
  spdlog::info("{}: hosting {} controller(s): {} over {}", self.id, hosted_.size(), names,
               member.vendor());
}

void CloudNode::measure_latency(const service::StepClock& clock) {
  // Senders tick at their kind's offset (the sensor gateway's, other cloud
  // nodes'); this node releases at its own offset of step j + delay.
  const double T = scenario_.timing.sample_time;
  const double pose_tick = runtime::tick_offset(runtime::ProcessKind::sensor_gateway);
  const double own_tick = runtime::tick_offset(runtime::ProcessKind::cloud_node);
  auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
  member_.bus().subscribe(bus::Handler<bus::PoseSample>(
      [this, &clock, T, pose_tick, own_tick, seconds](const bus::PoseSample& p) {
        for (const auto& h : hosted_) {
          if (static_cast<bus::AgentId>(h.plan.index) != p.agent) continue;
          const auto tick = clock.tick(p.step, pose_tick);
          const double took_s = seconds(member_.bus().arrival_time() - tick);
          if (latency_.add(h.pose_link, took_s, (h.plan.s + own_tick - pose_tick) * T,
                           clock.unix_time(tick))) {
            member_.count_late_sample();
          }
        }
      }));
  member_.bus().subscribe(bus::Handler<bus::PredictionSample>(
      [this, &clock, T, own_tick, seconds](const bus::PredictionSample& p) {
        for (const auto& h : hosted_) {
          for (std::size_t i = 0; i < h.plan.neighbors.size(); ++i) {
            const auto& n = h.plan.neighbors[i];
            if (static_cast<bus::AgentId>(n.agent) != p.agent) continue;
            const auto tick = clock.tick(p.step, own_tick);
            const double took_s = seconds(member_.bus().arrival_time() - tick);
            if (latency_.add(h.neighbor_links[i], took_s, n.delay * T, clock.unix_time(tick))) {
              member_.count_late_sample();
            }
          }
        }
      }));
}

void CloudNode::finish(const service::StepsRun& run, const service::StepClock& clock,
                       const std::optional<std::string>& stats) {
  for (const auto& h : hosted_) {
    spdlog::info(
        "{}: agent {}: {} steps, {} without cooperation (first predictions), {} with rows missing",
        member_.self().id, h.plan.name, run.ran, h.cooperation_waiting, h.rows_missing);
  }
  spdlog::info("{}: stopped after {} steps ({})", member_.self().id, run.ran, run.reason);
  if (!stats) return;
  service::write_json_stats(*stats, kProgram, run.ran, run.reason, [&](runtime::JsonWriter& json) {
    json.field("vendor", member_.vendor());
    clock.write_json(json);
    member_.write_clock_json(json);
    member_.write_dds_json(json);
    json.field("late_samples", latency_.late());
    latency_.write(json);
    json.field("dropped_samples", static_cast<long>(member_.dds().drops().total()));
    json.key("agents").begin_object();
    for (const auto& h : hosted_) {
      json.key(h.plan.name).begin_object();
      json.field("cooperation_waiting", h.cooperation_waiting);
      json.field("neighbor_rows_missing", h.rows_missing);
      const auto& c = *h.controller;
      json.field("poses_lost", c.poses_lost());
      json.field("predictions_lost", c.predictions_lost());
      json.field("measurements_missing", c.measurements_missing());
      json.field("measurements_revised", c.measurements_revised());
      json.field("measurements_ignored", c.measurements_ignored());
      json.field("neighbor_dropouts", c.neighbor_dropouts());
      json.field("warm_up_steps", c.warm_up_steps());
      json.end_object();
    }
    json.end_object();
  });
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return service::kExitUsage;
  if (!args.node) throw std::invalid_argument("name the cloud to host: --node CLOUD");
  service::RunMember member(*scenario, runtime::ProcessKind::cloud_node, *args.node, kProgram);
  CloudNode node(*scenario, member);
  return service::run_daemon(member, node, args);
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(
      argc, argv, kProgram, kDescription,
      {"--node", "--set", "--stats", "--seconds", "--epoch", "--await-peers", "--clock-skew"}, run);
}
