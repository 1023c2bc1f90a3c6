#pragma once
// The names a process goes by in its certificate, beside the public
// slot_of/subject_of of security_dir.hpp.

#include <string>

namespace smcpc::security::detail {

/// The organisation of every certificate (the subject's O).
inline constexpr const char* kOrganization = "smcpc";
/// The CA's common name.
inline constexpr const char* kCaCommonName = "smcpc-ca";

/// "smcpc-<16 hex digits of HMAC-SHA256(subject_key, id)>": the subject's
/// CN, also the name of the process's permissions grant.
std::string common_name_of(const std::string& process_id, const std::string& subject_key);

}  // namespace smcpc::security::detail
