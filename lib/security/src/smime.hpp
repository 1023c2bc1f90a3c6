#pragma once
// S/MIME signing of the governance and permissions documents.

#include <string>
#include <string_view>

#include "certificates.hpp"

namespace smcpc::security::detail {

/// `document` as a detached multipart/signed S/MIME message in text form
/// (what `openssl smime -sign -text` writes): the signed part carries a
/// "Content-Type: text/plain" header, the signer's certificate is included,
/// SHA-256 digest. Fast DDS 2.9 and Cyclone DDS 0.10 both verify with
/// PKCS7_TEXT and refuse a document signed without that header.
std::string smime_sign(const Credential& signer, std::string_view document);

}  // namespace smcpc::security::detail
