// slot_of and subject_of: pure functions of the process id, so that any
// process (or a test) finds its files and its subject without reading
// identities.json.

#include "names.hpp"

#include <algorithm>

#include "smcpc/security/keyed_name.hpp"
#include "smcpc/security/security_dir.hpp"

namespace smcpc::security {

std::string slot_of(const std::string& process_id) {
  std::string slot = process_id;
  std::replace(slot.begin(), slot.end(), '/', '.');
  return slot;
}

std::string subject_of(const std::string& process_id, const std::string& subject_key) {
  // RFC 2253 text, which lists the RDNs last first: the certificate's name
  // holds O, then CN (certificates.cpp), and both vendors print it this way.
  return "CN=" + detail::common_name_of(process_id, subject_key) + ",O=" + detail::kOrganization;
}

namespace detail {

std::string common_name_of(const std::string& process_id, const std::string& subject_key) {
  // 16 hex digits (64 bits) tell a run's processes apart with no realistic
  // collision, and keep the subject short in handshakes and logs.
  return std::string("smcpc-") + keyed_digest_hex(subject_key, process_id, 16);
}

}  // namespace detail
}  // namespace smcpc::security
