#pragma once
// Lockstep: a process computes step k as soon as everything that can be
// released by step k has arrived, and no sooner. These waits never give up
// on their own (a lockstep run is deterministic only if nothing is skipped);
// a stop signal ends them, and every launch.wait_report seconds without
// progress they say what they wait for, so a stalled run is never silent.

#include <chrono>
#include <functional>
#include <span>
#include <string>

#include "run_member.hpp"

namespace smcpc::service {

/// The samples of `kind` about `agent` up to the one stamped `step`: all of
/// them, from the stream's first (QueuedBus::complete_through()).
struct Need {
  bus::Topic kind = bus::Topic::pose;
  bus::AgentId agent = 0;
  bus::Step step = 0;
};

/// Blocks until `ready()`; in between, `block(slice)` waits for input for at
/// most `slice`. `missing()` describes what is still awaited for the report.
/// False on a stop signal.
[[nodiscard]] bool await_until(const std::string& who, bus::Step k, double report_every_s,
                               const std::function<bool()>& ready,
                               const std::function<void()>& block,
                               const std::function<std::string()>& missing);

/// await_until for DDS samples: drains the member's bus until every need is
/// met. `idle` runs after every slice (a gateway pumps its UDP link there).
[[nodiscard]] bool await_samples(RunMember& member, bus::Step k, std::span<const Need> needs,
                                 const std::function<void()>& idle = {});

}  // namespace smcpc::service
