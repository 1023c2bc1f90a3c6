#pragma once
// The texts of a security directory: the DDS Security governance and
// permissions XML (before signing) and identities.json.

#include <string>
#include <string_view>

#include "smcpc/security/security_dir.hpp"
#include "validity.hpp"

namespace smcpc::security::detail {

/// The domain's rules (security_dir.hpp, write_security_dir), elements in
/// the XSD's order: Fast DDS parses them strictly in that order.
std::string governance_xml(int domain_id);

/// `member`'s grant on `domain_id`: one allow_rule per topic, with its
/// publish then its subscribe, then <default>DENY</default>. The caller has
/// checked the member (security_dir.cpp): at least one grant, no topic
/// twice in the same direction.
std::string permissions_xml(const Member& member, const Plan& plan, const Validity& validity);

/// {"domain_id": D, "processes": {"<id>": {"slot": ..., "subject": ...}}}.
std::string identities_json(const Plan& plan);

/// `text` with &, <, >, " and ' as XML entities.
std::string xml_escape(std::string_view text);

}  // namespace smcpc::security::detail
