// slot_of and subject_of: pure functions of the process id, so that any
// process (or a test) finds its files and its subject without reading
// identities.json.

#include "names.hpp"

#include <openssl/evp.h>

#include <algorithm>

#include "openssl_util.hpp"
#include "smcpc/security/security_dir.hpp"

namespace smcpc::security {

std::string slot_of(const std::string& process_id) {
  std::string slot = process_id;
  std::replace(slot.begin(), slot.end(), '/', '.');
  return slot;
}

std::string subject_of(const std::string& process_id) {
  // RFC 2253 text, which lists the RDNs last first: the certificate's name
  // holds O, then CN (certificates.cpp), and both vendors print it this way.
  return "CN=" + detail::common_name_of(process_id) + ",O=" + detail::kOrganization;
}

namespace detail {

std::string common_name_of(const std::string& process_id) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  check(EVP_Digest(process_id.data(), process_id.size(), digest, &size, EVP_sha256(), nullptr),
        "EVP_Digest(SHA-256) of a process id");
  // 8 bytes (64 bits) tell a run's processes apart with no realistic collision,
  // and keep the subject short in discovery traffic and logs.
  static constexpr char kHex[] = "0123456789abcdef";
  std::string name = "smcpc-";
  for (unsigned int i = 0; i < 8 && i < size; ++i) {
    name += kHex[digest[i] >> 4];
    name += kHex[digest[i] & 0x0f];
  }
  return name;
}

}  // namespace detail
}  // namespace smcpc::security
