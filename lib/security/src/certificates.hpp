#pragma once
// The certificate authority and the identities it signs: EC P-256 keys,
// X.509 v3 certificates signed with ECDSA-SHA256 (the one signature both
// vendors' PKI-DH accepts for an EC CA).

#include <string>

#include "openssl_util.hpp"
#include "validity.hpp"

namespace smcpc::security::detail {

/// A key and the certificate of its public half.
struct Credential {
  PkeyPtr key;
  X509Ptr cert;
};

/// A self-signed CA, O=smcpc CN=smcpc-ca. It signs the identities and, as
/// the permissions CA, the governance and permissions documents too.
Credential make_ca(const Validity& validity);

/// An end-entity certificate "CN=<common_name>,O=smcpc" with a fresh key,
/// signed by `ca`.
Credential make_identity(const Credential& ca, const std::string& common_name,
                         const Validity& validity);

/// PEM texts, as the vendors read them from file:// URIs. The private key is
/// unencrypted PKCS#8: the processes start unattended, so the file's mode
/// (0600) is what protects it.
std::string certificate_pem(X509* cert);
std::string private_key_pem(EVP_PKEY* key);

}  // namespace smcpc::security::detail
