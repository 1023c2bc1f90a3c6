#include "opaque_names.hpp"

#include <utility>

#include "smcpc/security/keyed_name.hpp"
#include "smcpc/transport/topics.hpp"

namespace smcpc::service {

// 64 bits: names of one run never collide in practice, and the digest is
// keyed, so a guessed plain name cannot be checked against it.
constexpr std::size_t kHexDigits = 16;

OpaqueNames::OpaqueNames(std::string key) : key_(std::move(key)) {}

std::string OpaqueNames::digest(const std::string& what) const {
  return "smcpc-" + security::keyed_digest_hex(key_, what, kHexDigits);
}

// '_', not '-': DDS topic names are letters, digits, '_' and '/'.
std::string OpaqueNames::topic(bus::Topic t) const {
  return "smcpc_" + security::keyed_digest_hex(
                        key_, "topic:" + std::string(transport::topic_name(t)), kHexDigits);
}

std::string OpaqueNames::partition(const std::string& plain) const {
  return plain.empty() ? plain : digest("partition:" + plain);
}

std::string OpaqueNames::run(const std::string& plain) const {
  return plain.empty() || plain == "*" ? plain : digest("run:" + plain);
}

void OpaqueNames::apply(transport::DdsOptions& options) const {
  for (bus::Topic t : bus::kTopics) options.topic_names[bus::index(t)] = topic(t);
  options.run = run(options.run);
  for (auto& route : options.routes) {
    for (auto* list : {&route.partition_of_agent, &route.writes, &route.reads}) {
      for (auto& p : *list) p = partition(p);
    }
  }
}

}  // namespace smcpc::service
