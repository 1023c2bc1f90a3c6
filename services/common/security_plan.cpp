#include "security_plan.hpp"

#include <string>
#include <vector>

#include "smcpc/runtime/topology.hpp"
#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::service {
namespace {

using bus::Topic;

// A DDS partition pattern per partition of a routed topic; an unrouted one
// is in the run's own partition.
std::vector<std::string> patterns(const OpaqueNames& names, const std::string& run, Topic t,
                                  const std::vector<std::string>& partitions) {
  if (!runtime::routed(t)) return {transport::run_partition(run, "")};
  std::vector<std::string> out;
  out.reserve(partitions.size());
  for (const auto& p : partitions) {
    out.push_back(transport::run_partition(run, names.partition(p)));
  }
  return out;
}

}  // namespace

security::Plan security_plan(const config::Scenario& scenario, const OpaqueNames& names) {
  const auto topology = runtime::plan_topology(scenario);
  const std::string run =
      names.run(scenario.transport.run_id.empty() ? "*" : scenario.transport.run_id);
  security::Plan plan;
  plan.domain_id = scenario.transport.domain_id;
  for (const auto& p : topology.processes) {
    security::Member m;
    m.id = p.id;
    auto grant = [&](std::vector<security::TopicGrant>& to, Topic t, bool writing) {
      const auto& part = p.partitions[bus::index(t)];
      auto where = patterns(names, run, t, writing ? part.writes : part.reads);
      // A routed topic in no partition of its own: nothing to grant.
      if (where.empty()) return;
      to.push_back({names.topic(t), std::move(where)});
    };
    for (const Topic t : p.writes) grant(m.publish, t, true);
    for (const Topic t : p.reads) grant(m.subscribe, t, false);
    plan.members.push_back(std::move(m));
  }
  // The launcher's watcher reads every run's status (DdsOptions::
  // watch_every_run) and has no writer.
  security::Member launcher;
  launcher.id = kLauncherSlot;
  launcher.subscribe.push_back({names.topic(Topic::status), {transport::run_partition("*", "")}});
  plan.members.push_back(std::move(launcher));
  return plan;
}

}  // namespace smcpc::service
