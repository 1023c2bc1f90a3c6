#pragma once
// The participant of one bus, confined to loopback unless the user brought
// their own Cyclone configuration, and the error helpers every source uses.

#include <dds/dds.h>

#include <optional>
#include <string>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport::cyclonedds {

/// "<what>: <Cyclone's text for rc>".
std::string error_text(const std::string& what, dds_return_t rc);
/// Returns rc (an entity handle or a status) when it is >= 0, else throws
/// std::runtime_error with error_text(what, rc).
dds_return_t check(dds_return_t rc, const std::string& what);

/// A DomainParticipant. With `loopback_only` and no CYCLONEDDS_URI in the
/// environment, its domain is created explicitly from `config` (the shipped
/// loopback configuration, or the one made for transport.network: lan);
/// that domain is shared by every Participant of the same id in this
/// process (the first one's configuration holds) and deleted with the last
/// of them.
class Participant {
 public:
  /// Throws std::invalid_argument for a domain id outside 0..232. With
  /// `security`, the participant's QoS carries the DDS Security properties.
  Participant(int domain_id, bool loopback_only, const std::string& config,
              const std::optional<SecurityFiles>& security = std::nullopt);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  /// Deletes the participant and everything in it (Cyclone waits for running
  /// listener callbacks), then releases the domain. Idempotent.
  void close();

 private:
  int domain_id_;
  bool holds_domain_ = false;
  dds_entity_t participant_ = 0;
};

}  // namespace smcpc::transport::cyclonedds
