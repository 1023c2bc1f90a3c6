#pragma once
// What a Plan must be before anything is written, so that a bad plan leaves
// no half-made directory behind.

#include "smcpc/security/security_dir.hpp"

namespace smcpc::security::detail {

/// Throws std::runtime_error ("security plan: ...") naming the first fault:
/// a domain id outside 0..232 (the RTPS port mapping's range), valid_years
/// outside 1..100, an empty id, an id whose slot is "." or "..", two ids with
/// one slot, a member with no grant at all (the permissions schema wants a
/// rule in every grant, and Fast DDS refuses a participant without an
/// allow_rule), an empty topic, a topic
/// granted twice in one direction, or a control character in a topic or
/// partition (XML 1.0 cannot carry it).
void check_plan(const Plan& plan);

}  // namespace smcpc::security::detail
