#include "certificates.hpp"

#include <openssl/pem.h>

#include "names.hpp"

namespace smcpc::security::detail {

namespace {

PkeyPtr p256_key() {
  return PkeyPtr(
      check_ptr(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"), "EVP_PKEY_Q_keygen(EC P-256)"));
}

// O first, then CN: RFC 2253 text lists the RDNs in reverse, so this name
// prints "CN=<cn>,O=smcpc". Fast DDS compares a grant's <subject_name> with
// that text RDN by RDN in order; Cyclone compares the attributes unordered.
NamePtr name_of(const std::string& common_name) {
  NamePtr name(check_ptr(X509_NAME_new(), "X509_NAME_new"));
  const auto add = [&](const char* field, const std::string& value) {
    check(X509_NAME_add_entry_by_txt(name.get(), field, MBSTRING_UTF8,
                                     reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                     0),
          std::string("X509_NAME_add_entry_by_txt(") + field + ")");
  };
  add("O", kOrganization);
  add("CN", common_name);
  return name;
}

// A random positive 63-bit serial: unique per CA without keeping a counter,
// and never zero or negative (RFC 5280 4.1.2.2).
void set_random_serial(X509* cert) {
  BignumPtr serial(check_ptr(BN_new(), "BN_new"));
  check(BN_rand(serial.get(), 63, BN_RAND_TOP_ONE, BN_RAND_BOTTOM_ANY), "BN_rand(serial)");
  check_ptr(BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert)),
            "BN_to_ASN1_INTEGER(serial)");
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  const std::string step =
      std::string("X509V3_EXT_conf_nid(") + OBJ_nid2sn(nid) + "=" + value + ")";
  ExtensionPtr ext(check_ptr(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), step));
  check(X509_add_ext(cert, ext.get(), -1), "X509_add_ext(" + std::string(OBJ_nid2sn(nid)) + ")");
}

// The fields every certificate here shares; the issuer's name is set by the
// caller (a self-signed CA is its own issuer).
X509Ptr new_certificate(EVP_PKEY* key, const std::string& common_name, const Validity& validity) {
  X509Ptr cert(check_ptr(X509_new(), "X509_new"));
  check(X509_set_version(cert.get(), X509_VERSION_3), "X509_set_version");
  set_random_serial(cert.get());
  check(X509_set_subject_name(cert.get(), name_of(common_name).get()), "X509_set_subject_name");
  check_ptr(ASN1_TIME_set(X509_getm_notBefore(cert.get()), validity.not_before),
            "ASN1_TIME_set(notBefore)");
  check_ptr(ASN1_TIME_set(X509_getm_notAfter(cert.get()), validity.not_after),
            "ASN1_TIME_set(notAfter)");
  check(X509_set_pubkey(cert.get(), key), "X509_set_pubkey");
  return cert;
}

}  // namespace

Credential make_ca(const Validity& validity) {
  Credential ca{p256_key(), nullptr};
  ca.cert = new_certificate(ca.key.get(), kCaCommonName, validity);
  X509* cert = ca.cert.get();
  check(X509_set_issuer_name(cert, X509_get_subject_name(cert)), "X509_set_issuer_name(CA)");
  add_extension(cert, cert, NID_basic_constraints, "critical,CA:TRUE");
  // digitalSignature beside keyCertSign and cRLSign: this CA also signs the
  // S/MIME governance and permissions, and PKCS7_verify checks the signer
  // for the S/MIME signing purpose, which refuses a key usage without
  // digitalSignature ("unsuitable certificate purpose"). Cyclone DDS 0.10
  // and `openssl smime -verify` were seen refusing it; Fast DDS 2.9 makes
  // the same PKCS7_verify call.
  add_extension(cert, cert, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  add_extension(cert, cert, NID_subject_key_identifier, "hash");
  add_extension(cert, cert, NID_authority_key_identifier, "keyid:always");
  check(X509_sign(cert, ca.key.get(), EVP_sha256()), "X509_sign(CA)");
  return ca;
}

Credential make_identity(const Credential& ca, const std::string& common_name,
                         const Validity& validity) {
  Credential id{p256_key(), nullptr};
  id.cert = new_certificate(id.key.get(), common_name, validity);
  X509* cert = id.cert.get();
  check(X509_set_issuer_name(cert, X509_get_subject_name(ca.cert.get())), "X509_set_issuer_name");
  add_extension(cert, ca.cert.get(), NID_basic_constraints, "critical,CA:FALSE");
  // PKI-DH signs its handshake with this key; the key agreement itself uses
  // ephemeral keys, so no keyAgreement here.
  add_extension(cert, ca.cert.get(), NID_key_usage, "critical,digitalSignature");
  add_extension(cert, ca.cert.get(), NID_subject_key_identifier, "hash");
  add_extension(cert, ca.cert.get(), NID_authority_key_identifier, "keyid:always");
  check(X509_sign(cert, ca.key.get(), EVP_sha256()), "X509_sign(" + common_name + ")");
  return id;
}

std::string certificate_pem(X509* cert) {
  BioPtr out = memory_bio();
  check(PEM_write_bio_X509(out.get(), cert), "PEM_write_bio_X509");
  return text_of(out.get());
}

std::string private_key_pem(EVP_PKEY* key) {
  BioPtr out = memory_bio();
  check(PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr),
        "PEM_write_bio_PrivateKey");
  return text_of(out.get());
}

}  // namespace smcpc::security::detail
