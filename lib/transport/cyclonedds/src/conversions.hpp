#pragma once
// Domain samples <-> idlc's wire structs, and which struct, descriptor and
// topic belong to which domain type.

#include <dds/dds.h>

#include <vector>

#include "ActuationSample.h"
#include "CommandSample.h"
#include "PoseSample.h"
#include "PredictionSample.h"
#include "StatusSample.h"
#include "TruthSample.h"
#include "smcpc/bus/messages.hpp"
#include "smcpc/transport/topics.hpp"

namespace smcpc::transport::cyclonedds {

template <typename T>
struct WireTraits;

template <>
struct WireTraits<bus::PoseSample> {
  using Wire = smcpc_msg_PoseSample;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_PoseSample_desc; }
};
template <>
struct WireTraits<bus::PredictionSample> {
  using Wire = smcpc_msg_PredictionSample;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_PredictionSample_desc; }
};
template <>
struct WireTraits<bus::CommandSample> {
  using Wire = smcpc_msg_CommandSample;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_CommandSample_desc; }
};
template <>
struct WireTraits<bus::ActuationSample> {
  using Wire = smcpc_msg_ActuationSample;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_ActuationSample_desc; }
};
template <>
struct WireTraits<bus::TruthSample> {
  using Wire = smcpc_msg_TruthSample;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_TruthSample_desc; }
};
template <>
struct WireTraits<bus::StatusSample> {
  using Wire = smcpc_msg_StatusSample;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_StatusSample_desc; }
};

// to_wire: the result of a type with a sequence BORROWS the vector's memory
// (_release = false). dds_write serialises synchronously and never frees or
// writes through it, so the wire struct must only be written, must not
// outlive its source, and must never be passed to *_free or used for a take.
smcpc_msg_PoseSample to_wire(const bus::PoseSample& s);
smcpc_msg_PredictionSample to_wire(const bus::PredictionSample& s);
smcpc_msg_CommandSample to_wire(const bus::CommandSample& s);
smcpc_msg_ActuationSample to_wire(const bus::ActuationSample& s);
smcpc_msg_TruthSample to_wire(const bus::TruthSample& s);
/// A status on the wire, with the storage its clock readings borrow.
struct StatusWire {
  smcpc_msg_StatusSample sample{};
  std::vector<smcpc_msg_ClockReading> readings;
  // A copy would point into the original's readings; a move keeps the buffer.
  StatusWire() = default;
  StatusWire(const StatusWire&) = delete;
  StatusWire& operator=(const StatusWire&) = delete;
  StatusWire(StatusWire&&) = default;
  StatusWire& operator=(StatusWire&&) = default;
};
/// Process names are cut to the 128 characters of the IDL bound, the
/// readings to StatusSample::kMaxClockReadings.
StatusWire to_wire(const bus::StatusSample& s);

/// What dds_write takes for a to_wire result.
template <typename Wire>
const void* wire_data(const Wire& w) {
  return &w;
}
inline const void* wire_data(const StatusWire& w) {
  return &w.sample;
}

// from_wire copies everything (sequences included), so the source may be a
// loaned sample that is returned right afterwards.
bus::PoseSample from_wire(const smcpc_msg_PoseSample& w);
bus::PredictionSample from_wire(const smcpc_msg_PredictionSample& w);
bus::CommandSample from_wire(const smcpc_msg_CommandSample& w);
bus::ActuationSample from_wire(const smcpc_msg_ActuationSample& w);
bus::TruthSample from_wire(const smcpc_msg_TruthSample& w);
bus::StatusSample from_wire(const smcpc_msg_StatusSample& w);

}  // namespace smcpc::transport::cyclonedds
