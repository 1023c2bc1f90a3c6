#pragma once
// The names a secure run uses on the wire. DDS Security encrypts discovery
// and data, but each participant's permissions document, which names the
// topics and partitions it may use, crosses in clear in the authentication
// handshake. So a secure run names its topics, its clouds' partitions and
// its run id by a keyed digest (the key: names.key of the security
// directory, shared by the run's processes), and what an eavesdropper sees
// names nothing.

#include <string>

#include "smcpc/bus/topics.hpp"
#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::service {

class OpaqueNames {
 public:
  /// `key`: the contents of names.key (hex).
  explicit OpaqueNames(std::string key);

  /// "smcpc_" and 16 hex digits: the topic's DDS name.
  std::string topic(bus::Topic t) const;
  /// A route's partition ("smcpc/cloud/<cloud>") as "smcpc-" and 16 hex
  /// digits; "" stays "".
  std::string partition(const std::string& plain) const;
  /// A run id the same way; "" and the wildcard "*" stay as they are.
  std::string run(const std::string& plain) const;

  /// Renames every topic, the run and every route partition of `options`.
  void apply(transport::DdsOptions& options) const;

 private:
  std::string digest(const std::string& what) const;
  std::string key_;
};

}  // namespace smcpc::service
