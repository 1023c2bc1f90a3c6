#include "openssl_util.hpp"

#include <openssl/err.h>

#include <climits>
#include <stdexcept>

namespace smcpc::security::detail {

void throw_openssl(std::string_view step) {
  std::string message = "OpenSSL " + std::string(step);
  // Every queued error, oldest first: the first is usually the cause, the
  // last the layer that gave up.
  bool first = true;
  while (const unsigned long code = ERR_get_error()) {
    char text[256];
    ERR_error_string_n(code, text, sizeof text);
    message += first ? ": " : "; ";
    message += text;
    first = false;
  }
  if (first) message += ": failed (no OpenSSL error queued)";
  throw std::runtime_error(message);
}

BioPtr memory_bio() {
  return BioPtr(check_ptr(BIO_new(BIO_s_mem()), "BIO_new(BIO_s_mem)"));
}

BioPtr memory_bio(std::string_view text) {
  if (text.size() > static_cast<std::size_t>(INT_MAX)) {
    throw std::runtime_error("OpenSSL BIO_new_mem_buf: text too large");
  }
  return BioPtr(
      check_ptr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
}

std::string text_of(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  if (size <= 0 || data == nullptr) return {};
  return std::string(data, static_cast<std::size_t>(size));
}

}  // namespace smcpc::security::detail
