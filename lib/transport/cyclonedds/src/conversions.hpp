#pragma once
// Domain samples <-> idlc's wire structs, and which struct, descriptor and
// topic belong to which domain type.

#include <dds/dds.h>

#include "ActuationSample.h"
#include "CommandSample.h"
#include "PoseSample.h"
#include "PredictionSample.h"
#include "StatusSample.h"
#include "TruthSample.h"
#include "smcpc/runtime/messages.hpp"
#include "smcpc/transport/topics.hpp"

namespace smcpc::transport::cyclonedds {

template <typename T>
struct WireTraits;

template <>
struct WireTraits<runtime::PoseSample> {
  using Wire = smcpc_msg_PoseSample;
  static constexpr Topic topic = Topic::pose;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_PoseSample_desc; }
};
template <>
struct WireTraits<runtime::PredictionSample> {
  using Wire = smcpc_msg_PredictionSample;
  static constexpr Topic topic = Topic::prediction;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_PredictionSample_desc; }
};
template <>
struct WireTraits<runtime::CommandSample> {
  using Wire = smcpc_msg_CommandSample;
  static constexpr Topic topic = Topic::command;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_CommandSample_desc; }
};
template <>
struct WireTraits<runtime::ActuationSample> {
  using Wire = smcpc_msg_ActuationSample;
  static constexpr Topic topic = Topic::actuation;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_ActuationSample_desc; }
};
template <>
struct WireTraits<runtime::TruthSample> {
  using Wire = smcpc_msg_TruthSample;
  static constexpr Topic topic = Topic::truth;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_TruthSample_desc; }
};
template <>
struct WireTraits<runtime::StatusSample> {
  using Wire = smcpc_msg_StatusSample;
  static constexpr Topic topic = Topic::status;
  static const dds_topic_descriptor_t* descriptor() { return &smcpc_msg_StatusSample_desc; }
};

// to_wire: the result of a type with a sequence BORROWS the vector's memory
// (_release = false). dds_write serialises synchronously and never frees or
// writes through it, so the wire struct must only be written, must not
// outlive its source, and must never be passed to *_free or used for a take.
smcpc_msg_PoseSample to_wire(const runtime::PoseSample& s);
smcpc_msg_PredictionSample to_wire(const runtime::PredictionSample& s);
smcpc_msg_CommandSample to_wire(const runtime::CommandSample& s);
smcpc_msg_ActuationSample to_wire(const runtime::ActuationSample& s);
smcpc_msg_TruthSample to_wire(const runtime::TruthSample& s);
/// The process name is cut to the 128 characters of the IDL bound.
smcpc_msg_StatusSample to_wire(const runtime::StatusSample& s);

// from_wire copies everything (sequences included), so the source may be a
// loaned sample that is returned right afterwards.
runtime::PoseSample from_wire(const smcpc_msg_PoseSample& w);
runtime::PredictionSample from_wire(const smcpc_msg_PredictionSample& w);
runtime::CommandSample from_wire(const smcpc_msg_CommandSample& w);
runtime::ActuationSample from_wire(const smcpc_msg_ActuationSample& w);
runtime::TruthSample from_wire(const smcpc_msg_TruthSample& w);
runtime::StatusSample from_wire(const smcpc_msg_StatusSample& w);

}  // namespace smcpc::transport::cyclonedds
