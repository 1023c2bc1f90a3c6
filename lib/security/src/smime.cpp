#include "smime.hpp"

namespace smcpc::security::detail {

std::string smime_sign(const Credential& signer, std::string_view document) {
  constexpr int kFlags = PKCS7_DETACHED | PKCS7_TEXT;
  // Without PKCS7_STREAM, PKCS7_sign reads its input to the end to compute
  // the signature, and SMIME_write_PKCS7 then copies the (detached) content
  // from a BIO of its own: one BIO cannot serve both.
  BioPtr to_sign = memory_bio(document);
  Pkcs7Ptr p7(
      check_ptr(PKCS7_sign(signer.cert.get(), signer.key.get(), nullptr, to_sign.get(), kFlags),
                "PKCS7_sign"));
  BioPtr content = memory_bio(document);
  BioPtr out = memory_bio();
  check(SMIME_write_PKCS7(out.get(), p7.get(), content.get(), kFlags), "SMIME_write_PKCS7");
  return text_of(out.get());
}

}  // namespace smcpc::security::detail
