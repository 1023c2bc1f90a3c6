#include "device_service.hpp"

#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "smcpc/devices/frame_receiver.hpp"
#include "stop_signal.hpp"
#include "wall_clock.hpp"

namespace smcpc::service {

namespace {

// The steady-clock instant of a wall-clock time (steady: immune to clock
// steps during the run; the wall clock only places the shared epoch).
StepClock::Clock::time_point steady_epoch(std::optional<double> epoch_s) {
  const auto now = StepClock::Clock::now();
  if (!epoch_s) return now;
  const double wall_now = wall_clock_s();
  return now + std::chrono::duration_cast<StepClock::Clock::duration>(
                   std::chrono::duration<double>(*epoch_s - wall_now));
}

}  // namespace

StepClock::StepClock(double period_s, double offset_fraction, std::optional<double> epoch_s,
                     std::optional<double> run_for_s)
    : period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s))),
      base_(steady_epoch(epoch_s)),
      epoch_(base_ + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(period_s * offset_fraction))) {
  unix_at_base_s_ = wall_clock_s() + std::chrono::duration<double>(base_ - Clock::now()).count();
  if (run_for_s) {
    end_ = Clock::now() +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*run_for_s));
  }
}

bus::Step StepClock::first_step() const {
  const auto now = Clock::now();
  if (now <= epoch_) return 0;
  // The next step still to come: one that is already due is missed.
  return (now - epoch_) / period_ + 1;
}

bool StepClock::wait_for_step(bus::Step k, const std::function<void(Clock::duration)>& wait) {
  const auto due = epoch_ + period_ * k;
  for (;;) {
    if (stop_requested()) {
      reason_ = service::stop_reason();
      return false;
    }
    const auto now = Clock::now();
    if (end_ && now >= *end_) {
      reason_ = "--seconds";
      return false;
    }
    if (now >= due) {
      wait(Clock::duration::zero());  // what is queued, even when behind
      const auto late = Clock::now() - due;
      const double late_ms = std::chrono::duration<double, std::milli>(late).count();
      max_late_ms_ = std::max(max_late_ms_, late_ms);
      if (late > period_ / 2) {
        ++misses_;
        if (miss_log_.size() < kMissLog) {
          miss_log_.push_back({k, unix_time(due), late_ms});
        }
        spdlog::warn("step {}: began {:.1f} ms late, beyond half the period (deadline miss {})", k,
                     late_ms, misses_);
      }
      return true;
    }
    // Bounded slices, so a signal or the end is noticed within 50 ms.
    auto slice = std::min<Clock::duration>(due - now, std::chrono::milliseconds(50));
    if (end_) slice = std::min<Clock::duration>(slice, *end_ - now);
    wait(slice);
  }
}

void StepClock::write_json(runtime::JsonWriter& json) const {
  json.field("deadline_misses", misses_);
  json.field("max_start_late_ms", max_late_ms_);
  json.key("deadline_miss_log").begin_array();
  for (const auto& m : miss_log_) {
    json.begin_object();
    json.field("step", static_cast<long long>(m.step));
    json.field("due_unix_s", m.due_unix_s);
    json.field("late_ms", m.late_ms);
    json.end_object();
  }
  json.end_array();
}

bool StepClock::wait_for_step(bus::Step k, devices::FrameLink& link) {
  return wait_for_step(k, [&](Clock::duration d) { link.pump(d); });
}

bool StepClock::wait_for_step(bus::Step k, runtime::QueuedBus& bus) {
  return wait_for_step(k, [&](Clock::duration d) {
    if (d > Clock::duration::zero()) bus.wait_for_arrival(d);
    bus.drain();
  });
}

int max_resends(const config::Scenario& scenario) {
  return static_cast<int>(std::min(1e6, std::ceil(60.0 / scenario.devices.resend_timeout)));
}

void settle_link(devices::FrameLink& link, bool lockstep) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  link.pump(std::chrono::nanoseconds::zero());
  if (!lockstep) return;
  while (link.outstanding() > 0 && std::chrono::steady_clock::now() < end) {
    link.pump(std::chrono::milliseconds(5));
  }
  if (link.outstanding() > 0) {
    spdlog::warn("link {}: {} frame(s) still unacknowledged 5 s after the last step",
                 devices::to_string(link.local_endpoint()), link.outstanding());
    return;
  }
  if (stop_requested()) return;  // told to stop: leave now
  // Ten resend periods without a datagram: a peer still resending because
  // our ack was lost has been heard from and answered by then (unless the
  // network dropped ten in a row). 50 ms at least, 1 s at most.
  const auto quiet = std::clamp<std::chrono::nanoseconds>(
      10 * link.resend_timeout(), std::chrono::milliseconds(50), std::chrono::seconds(1));
  const std::size_t heard = link.linger(quiet, end - std::chrono::steady_clock::now());
  if (heard > 0) {
    spdlog::info("link {}: {} datagram(s) taken while lingering after the last step",
                 devices::to_string(link.local_endpoint()), heard);
  }
}

void write_link_stats(runtime::JsonWriter& json, const devices::FrameLink& link) {
  const auto& s = link.socket();
  json.key("udp").begin_object();
  json.field("local", devices::to_string(link.local_endpoint()));
  json.field("authenticated", link.authenticated());
  json.field("received", static_cast<long long>(s.received()));
  json.field("truncated", static_cast<long long>(s.truncated()));
  json.field("receive_errors", static_cast<long long>(s.receive_errors()));
  json.field("sent", static_cast<long long>(s.sent()));
  json.field("send_errors", static_cast<long long>(s.send_errors()));
  json.field("acks_sent", static_cast<long long>(link.acks_sent()));
  const auto& c = link.sender().counters();
  json.field("resent", static_cast<long long>(c.resent));
  json.field("lost", static_cast<long long>(c.lost));
  json.field("unmatched_acks", static_cast<long long>(c.unmatched_acks));
  json.end_object();
  const auto& r = link.receiver();
  json.key("drops").begin_object();
  for (std::size_t i = 0; i < devices::kRejectReasons; ++i) {
    const auto reason = static_cast<devices::RejectReason>(i);
    json.field(devices::reject_reason_name(reason), static_cast<long long>(r.count(reason)));
  }
  json.end_object();
  json.field("drops_total", static_cast<long long>(r.total()));
  json.field("accepted", static_cast<long long>(r.accepted()));
}

void write_json_stats(const std::string& path, const char* program, long steps,
                      const std::string& stopped_by,
                      const std::function<void(runtime::JsonWriter&)>& extra) {
  std::ostringstream body;
  runtime::JsonWriter json(body);
  json.begin_object();
  json.field("program", program);
  json.field("steps", steps);
  json.field("stopped_by", stopped_by);
  // CPU time of the whole process [s], user + system (the scale benchmark's
  // CPU per process).
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  json.field("cpu_s",
             static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                 1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec));
  extra(json);
  json.end_object();
  body << '\n';
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write the stats file " + tmp);
    out << body.str();
    if (!out.flush()) throw std::runtime_error("cannot write the stats file " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void write_stats(const std::optional<std::string>& path, const char* program, long steps,
                 const std::string& stopped_by, const devices::FrameLink& link,
                 const std::function<void(runtime::JsonWriter&)>& extra) {
  if (!path) return;
  write_json_stats(*path, program, steps, stopped_by, [&](runtime::JsonWriter& json) {
    write_link_stats(json, link);
    extra(json);
  });
}

devices::Ipv4Endpoint endpoint(const config::UdpEndpoint& e) {
  return devices::parse_ipv4(e.host, e.port);
}

}  // namespace smcpc::service
