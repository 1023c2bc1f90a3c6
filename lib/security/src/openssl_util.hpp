#pragma once
// Ownership of libcrypto objects and its errors as exceptions, so that the
// rest of the library has no free() to forget and no return code to ignore.

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <memory>
#include <string>
#include <string_view>

namespace smcpc::security::detail {

/// A unique_ptr deleter calling libcrypto's own free function.
template <auto Free>
struct Freer {
  template <typename T>
  void operator()(T* p) const noexcept {
    Free(p);
  }
};

using PkeyPtr = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY_free>>;
using X509Ptr = std::unique_ptr<X509, Freer<X509_free>>;
using NamePtr = std::unique_ptr<X509_NAME, Freer<X509_NAME_free>>;
using ExtensionPtr = std::unique_ptr<X509_EXTENSION, Freer<X509_EXTENSION_free>>;
using BignumPtr = std::unique_ptr<BIGNUM, Freer<BN_free>>;
using BioPtr = std::unique_ptr<BIO, Freer<BIO_free_all>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Freer<PKCS7_free>>;

/// Throws std::runtime_error "OpenSSL <step>: <the queued error texts>" and
/// empties libcrypto's error queue, so a later step does not report ours.
[[noreturn]] void throw_openssl(std::string_view step);

/// libcrypto's success convention (1, or a positive size): anything else throws.
inline void check(int rc, std::string_view step) {
  if (rc <= 0) throw_openssl(step);
}

/// A new object, or an exception naming the step that could not make it.
template <typename T>
T* check_ptr(T* p, std::string_view step) {
  if (p == nullptr) throw_openssl(step);
  return p;
}

/// An empty memory BIO to write into.
BioPtr memory_bio();
/// A read-only memory BIO over `text` (which must outlive it).
BioPtr memory_bio(std::string_view text);
/// What has been written into a memory BIO.
std::string text_of(BIO* bio);

}  // namespace smcpc::security::detail
