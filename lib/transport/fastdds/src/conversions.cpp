#include "conversions.hpp"

#include <algorithm>
#include <utility>

namespace smcpc::transport::fastdds {

// The StatusSample.process bound of the IDL (string<128>).
constexpr std::size_t kProcessBound = 128;
// And of StatusSample.run (string<64>).
constexpr std::size_t kRunBound = 64;

void to_wire(const bus::PoseSample& in, msg::PoseSample& out) {
  out.agent(in.agent);
  out.step(in.step);
  out.x(in.x);
  out.y(in.y);
  out.phi(in.phi);
}

void to_wire(const bus::PredictionSample& in, msg::PredictionSample& out) {
  out.agent(in.agent);
  out.step(in.step);
  out.first_step(in.first_step);
  out.rows() = in.rows;
}

void to_wire(const bus::CommandSample& in, msg::CommandSample& out) {
  out.agent(in.agent);
  out.step(in.step);
  out.inputs() = in.inputs;
}

void to_wire(const bus::ActuationSample& in, msg::ActuationSample& out) {
  out.agent(in.agent);
  out.step(in.step);
  out.fx(in.fx);
  out.fy(in.fy);
  out.torque(in.torque);
}

void to_wire(const bus::TruthSample& in, msg::TruthSample& out) {
  out.agent(in.agent);
  out.step(in.step);
  std::copy(in.state.begin(), in.state.end(), out.state().begin());
  std::copy(in.input.begin(), in.input.end(), out.input().begin());
}

void to_wire(const bus::StatusSample& in, msg::StatusSample& out) {
  out.process(in.process.substr(0, kProcessBound));
  out.step(in.step);
  out.state(static_cast<uint8_t>(in.state));
  out.deadline_misses(in.deadline_misses);
  out.late_samples(in.late_samples);
  out.dropped_samples(in.dropped_samples);
  out.latency_s(in.latency_s);
  out.epoch_s(in.epoch_s);
  out.run(in.run.substr(0, kRunBound));
  out.sent_s(in.sent_s);
  const std::size_t readings =
      std::min(in.clock_readings.size(), bus::StatusSample::kMaxClockReadings);
  auto& wire = out.clock_readings();
  wire.resize(readings);
  for (std::size_t i = 0; i < readings; ++i) {
    wire[i].process(in.clock_readings[i].process.substr(0, kProcessBound));
    wire[i].one_way_s(in.clock_readings[i].one_way_s);
  }
  out.clock_offset_s(in.clock_offset_s);
  out.clock_offset_error_s(in.clock_offset_error_s);
}

void from_wire(const msg::PoseSample& in, bus::PoseSample& out) {
  out.agent = in.agent();
  out.step = in.step();
  out.x = in.x();
  out.y = in.y();
  out.phi = in.phi();
}

void from_wire(const msg::PredictionSample& in, bus::PredictionSample& out) {
  out.agent = in.agent();
  out.step = in.step();
  out.first_step = in.first_step();
  out.rows = in.rows();
}

void from_wire(const msg::CommandSample& in, bus::CommandSample& out) {
  out.agent = in.agent();
  out.step = in.step();
  out.inputs = in.inputs();
}

void from_wire(const msg::ActuationSample& in, bus::ActuationSample& out) {
  out.agent = in.agent();
  out.step = in.step();
  out.fx = in.fx();
  out.fy = in.fy();
  out.torque = in.torque();
}

void from_wire(const msg::TruthSample& in, bus::TruthSample& out) {
  out.agent = in.agent();
  out.step = in.step();
  std::copy(in.state().begin(), in.state().end(), out.state.begin());
  std::copy(in.input().begin(), in.input().end(), out.input.begin());
}

void from_wire(const msg::StatusSample& in, bus::StatusSample& out) {
  out.process = in.process();
  out.step = in.step();
  // Unknown states from a newer peer read as failed rather than being trusted.
  out.state = in.state() <= 3 ? static_cast<bus::StatusSample::State>(in.state())
                              : bus::StatusSample::State::failed;
  out.deadline_misses = in.deadline_misses();
  out.late_samples = in.late_samples();
  out.dropped_samples = in.dropped_samples();
  out.latency_s = in.latency_s();
  out.epoch_s = in.epoch_s();
  out.run = in.run();
  out.sent_s = in.sent_s();
  out.clock_readings.clear();
  out.clock_readings.reserve(in.clock_readings().size());
  for (const auto& r : in.clock_readings()) {
    bus::ClockReading c;
    c.process = r.process();  // a bounded string: assigned, as process above
    c.one_way_s = r.one_way_s();
    out.clock_readings.push_back(std::move(c));
  }
  out.clock_offset_s = in.clock_offset_s();
  out.clock_offset_error_s = in.clock_offset_error_s();
}

}  // namespace smcpc::transport::fastdds
