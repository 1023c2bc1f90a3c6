# lib/security: the files a DDS Security run needs (a CA, one identity and
# one signed permissions document per process, the signed governance), made
# with libcrypto, and the keyed digests that name a secure run's topics
# (keyed_name.hpp). It knows topics and partitions only as strings, so it
# links neither the bus nor a DDS vendor.
find_package(OpenSSL 3 REQUIRED)
add_library(smcpc_security STATIC
  src/certificates.cpp
  src/documents.cpp
  src/files.cpp
  src/keyed_name.cpp
  src/names.cpp
  src/openssl_util.cpp
  src/plan_check.cpp
  src/security_dir.cpp
  src/smime.cpp
  src/validity.cpp)
target_include_directories(smcpc_security PUBLIC include)
target_link_libraries(smcpc_security PRIVATE OpenSSL::Crypto smcpc_warnings)
