#include "conversions.hpp"

#include <algorithm>
#include <cstring>

namespace smcpc::transport::cyclonedds {
namespace {

dds_sequence_double borrow(const std::vector<double>& v) {
  dds_sequence_double seq{};
  // Cyclone's sequence is not const-correct; dds_write only reads it.
  seq._buffer = const_cast<double*>(v.data());
  seq._length = static_cast<std::uint32_t>(v.size());
  seq._maximum = seq._length;
  seq._release = false;  // not Cyclone's to free
  return seq;
}

// Into a char[N] of a bounded IDL string: at most N - 1 characters and a NUL.
template <std::size_t N>
void put_bounded(char (&to)[N], const std::string& from) {
  const std::size_t n = std::min(from.size(), N - 1);
  std::memcpy(to, from.data(), n);
  to[n] = '\0';
}

std::vector<double> copy(const dds_sequence_double& seq) {
  if (seq._length == 0 || seq._buffer == nullptr) return {};
  return std::vector<double>(seq._buffer, seq._buffer + seq._length);
}

}  // namespace

smcpc_msg_PoseSample to_wire(const bus::PoseSample& s) {
  smcpc_msg_PoseSample w{};
  w.agent = s.agent;
  w.step = s.step;
  w.x = s.x;
  w.y = s.y;
  w.phi = s.phi;
  return w;
}

smcpc_msg_PredictionSample to_wire(const bus::PredictionSample& s) {
  smcpc_msg_PredictionSample w{};
  w.agent = s.agent;
  w.step = s.step;
  w.first_step = s.first_step;
  w.rows = borrow(s.rows);
  return w;
}

smcpc_msg_CommandSample to_wire(const bus::CommandSample& s) {
  smcpc_msg_CommandSample w{};
  w.agent = s.agent;
  w.step = s.step;
  w.inputs = borrow(s.inputs);
  return w;
}

smcpc_msg_ActuationSample to_wire(const bus::ActuationSample& s) {
  smcpc_msg_ActuationSample w{};
  w.agent = s.agent;
  w.step = s.step;
  w.fx = s.fx;
  w.fy = s.fy;
  w.torque = s.torque;
  return w;
}

smcpc_msg_TruthSample to_wire(const bus::TruthSample& s) {
  static_assert(sizeof(smcpc_msg_TruthSample::state) / sizeof(double) == 6);
  static_assert(sizeof(smcpc_msg_TruthSample::input) / sizeof(double) == 3);
  smcpc_msg_TruthSample w{};
  w.agent = s.agent;
  w.step = s.step;
  std::copy(s.state.begin(), s.state.end(), w.state);
  std::copy(s.input.begin(), s.input.end(), w.input);
  return w;
}

StatusWire to_wire(const bus::StatusSample& s) {
  StatusWire out;
  smcpc_msg_StatusSample& w = out.sample;
  // string<128> is char[129]: at most 128 characters and always a NUL.
  put_bounded(w.process, s.process);
  w.step = s.step;
  w.state = static_cast<std::uint8_t>(s.state);
  w.deadline_misses = s.deadline_misses;
  w.late_samples = s.late_samples;
  w.dropped_samples = s.dropped_samples;
  w.latency_s = s.latency_s;
  w.epoch_s = s.epoch_s;
  put_bounded(w.run, s.run);
  w.sent_s = s.sent_s;
  const std::size_t readings =
      std::min(s.clock_readings.size(), bus::StatusSample::kMaxClockReadings);
  out.readings.resize(readings);
  for (std::size_t i = 0; i < readings; ++i) {
    put_bounded(out.readings[i].process, s.clock_readings[i].process);
    out.readings[i].one_way_s = s.clock_readings[i].one_way_s;
  }
  // Borrowed like the double sequences; a move of `out` keeps the buffer.
  w.clock_readings._buffer = out.readings.data();
  w.clock_readings._length = static_cast<std::uint32_t>(readings);
  w.clock_readings._maximum = w.clock_readings._length;
  w.clock_readings._release = false;
  w.clock_offset_s = s.clock_offset_s;
  w.clock_offset_error_s = s.clock_offset_error_s;
  return out;
}

bus::PoseSample from_wire(const smcpc_msg_PoseSample& w) {
  bus::PoseSample s;
  s.agent = w.agent;
  s.step = w.step;
  s.x = w.x;
  s.y = w.y;
  s.phi = w.phi;
  return s;
}

bus::PredictionSample from_wire(const smcpc_msg_PredictionSample& w) {
  bus::PredictionSample s;
  s.agent = w.agent;
  s.step = w.step;
  s.first_step = w.first_step;
  s.rows = copy(w.rows);
  return s;
}

bus::CommandSample from_wire(const smcpc_msg_CommandSample& w) {
  bus::CommandSample s;
  s.agent = w.agent;
  s.step = w.step;
  s.inputs = copy(w.inputs);
  return s;
}

bus::ActuationSample from_wire(const smcpc_msg_ActuationSample& w) {
  bus::ActuationSample s;
  s.agent = w.agent;
  s.step = w.step;
  s.fx = w.fx;
  s.fy = w.fy;
  s.torque = w.torque;
  return s;
}

bus::TruthSample from_wire(const smcpc_msg_TruthSample& w) {
  bus::TruthSample s;
  s.agent = w.agent;
  s.step = w.step;
  std::copy(std::begin(w.state), std::end(w.state), s.state.begin());
  std::copy(std::begin(w.input), std::end(w.input), s.input.begin());
  return s;
}

bus::StatusSample from_wire(const smcpc_msg_StatusSample& w) {
  bus::StatusSample s;
  // Bounded even if a peer sent no terminating NUL.
  s.process.assign(w.process, strnlen(w.process, sizeof(w.process)));
  s.step = w.step;
  // Any byte is a valid value of the uint8_t-based enum; unknown states are
  // passed on as they came.
  s.state = static_cast<bus::StatusSample::State>(w.state);
  s.deadline_misses = w.deadline_misses;
  s.late_samples = w.late_samples;
  s.dropped_samples = w.dropped_samples;
  s.latency_s = w.latency_s;
  s.epoch_s = w.epoch_s;
  s.run.assign(w.run, strnlen(w.run, sizeof(w.run)));
  s.sent_s = w.sent_s;
  if (w.clock_readings._buffer != nullptr) {
    s.clock_readings.reserve(w.clock_readings._length);
    for (std::uint32_t i = 0; i < w.clock_readings._length; ++i) {
      const auto& r = w.clock_readings._buffer[i];
      s.clock_readings.push_back(
          {std::string(r.process, strnlen(r.process, sizeof(r.process))), r.one_way_s});
    }
  }
  s.clock_offset_s = w.clock_offset_s;
  s.clock_offset_error_s = w.clock_offset_error_s;
  return s;
}

}  // namespace smcpc::transport::cyclonedds
