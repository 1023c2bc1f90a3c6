#pragma once
// Domain sample <-> Fast DDS generated wire type, field by field.

#include "ActuationSample.h"
#include "CommandSample.h"
#include "PoseSample.h"
#include "PredictionSample.h"
#include "StatusSample.h"
#include "TruthSample.h"
#include "smcpc/runtime/messages.hpp"

namespace smcpc::transport::fastdds {

void to_wire(const runtime::PoseSample& in, msg::PoseSample& out);
void to_wire(const runtime::PredictionSample& in, msg::PredictionSample& out);
void to_wire(const runtime::CommandSample& in, msg::CommandSample& out);
void to_wire(const runtime::ActuationSample& in, msg::ActuationSample& out);
void to_wire(const runtime::TruthSample& in, msg::TruthSample& out);
void to_wire(const runtime::StatusSample& in, msg::StatusSample& out);

void from_wire(const msg::PoseSample& in, runtime::PoseSample& out);
void from_wire(const msg::PredictionSample& in, runtime::PredictionSample& out);
void from_wire(const msg::CommandSample& in, runtime::CommandSample& out);
void from_wire(const msg::ActuationSample& in, runtime::ActuationSample& out);
void from_wire(const msg::TruthSample& in, runtime::TruthSample& out);
void from_wire(const msg::StatusSample& in, runtime::StatusSample& out);

}  // namespace smcpc::transport::fastdds
