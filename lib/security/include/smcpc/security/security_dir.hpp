#pragma once
// What a secure run needs on disk, made with OpenSSL (libcrypto): a
// certificate authority, one identity per process, the governance document
// and one signed permissions document per process (DDS Security 1.1, the
// builtin PKI-DH, Access-Permissions and AES-GCM-GMAC plugins that both
// Fast DDS 2.9 and Cyclone DDS 0.10 ship). The layout is in docs/security.md.
//
// This library knows DDS names only as strings (topics, partitions): what a
// process may publish and subscribe is decided by the caller.

#include <filesystem>
#include <string>
#include <vector>

namespace smcpc::security {

/// One topic a process may publish or subscribe, in these partitions
/// (DDS Security fnmatch patterns; `*` also matches '/'). An empty list
/// means the default partition only.
struct TopicGrant {
  std::string topic;
  std::vector<std::string> partitions;
};

/// One process of the run.
struct Member {
  std::string id;  ///< the process id ("cloud-node/A"): names its slot and its certificate
  std::vector<TopicGrant> publish;
  std::vector<TopicGrant> subscribe;
};

/// A secret file of the directory, written with mode 0600 before ca.pem
/// (so a directory holding ca.pem holds it too).
struct SecretFile {
  std::string name;  ///< a plain file name in the directory, no '/'
  std::string content;
};

struct Plan {
  int domain_id = 0;  ///< the one DDS domain the governance and permissions allow
  std::vector<Member> members;
  /// Years the CA, the identities and the permissions are valid, from now.
  int valid_years = 10;
  /// The key of the subjects' names (subject_of): at least 16 characters.
  /// Keyed, so that whoever sees a certificate in the handshake cannot try
  /// the ids a topology would use and tell which process it belongs to.
  std::string subject_key{};
  std::vector<SecretFile> secrets{};
};

/// The files of one process, all absolute.
struct IdentityFiles {
  std::filesystem::path identity_ca;           ///< DIR/ca.pem
  std::filesystem::path identity_certificate;  ///< DIR/<slot>/identity.pem
  std::filesystem::path private_key;           ///< DIR/<slot>/identity.key (mode 0600)
  std::filesystem::path permissions_ca;        ///< DIR/ca.pem (one CA signs everything)
  std::filesystem::path governance;            ///< DIR/governance.p7s
  std::filesystem::path permissions;           ///< DIR/<slot>/permissions.p7s
};

/// A process id as a directory name: '/' becomes '.'.
std::string slot_of(const std::string& process_id);

/// The certificate subject of a process: "CN=smcpc-<16 hex digits of
/// HMAC-SHA256(subject_key, id)>,O=smcpc". Opaque on purpose: the
/// certificate crosses in clear in the handshake, and the id names clouds
/// and agents.
std::string subject_of(const std::string& process_id, const std::string& subject_key);

/// The files of `process_id` under `dir` (made absolute); they need not exist.
IdentityFiles identity_files(const std::filesystem::path& dir, const std::string& process_id);

/// Writes into `dir` (created if missing; it must not already hold a ca.pem):
///   ca.pem, ca.key (0600)            the CA: EC P-256, self-signed
///   governance.xml, governance.p7s   the domain's rules, signed by the CA
///   <slot>/identity.pem, .key (0600) the process's certificate, by the CA
///   <slot>/permissions.xml, .p7s     its grant, signed by the CA
///   identities.json                  {"domain_id": D, "processes":
///                                      {"<id>": {"slot": ..., "subject": ...}}}
///   each of plan.secrets (0600)
/// The governance: no unauthenticated participant, join access control on,
/// discovery, liveliness and RTPS protection ENCRYPT, and for every topic
/// read and write access control on with metadata and data ENCRYPT.
/// A permissions grant allows exactly its member's publish and subscribe
/// grants on `domain_id` (one allow_rule per topic) and denies the rest.
/// The plan is checked before anything is written ("security plan: ..."):
/// domain id 0..232, valid_years 1..100, a subject key of 16 characters or
/// more, distinct non-empty ids with distinct slots, every member granted at
/// least one topic, no topic twice in one direction, secrets with plain
/// names that are none of the other files'. ca.pem is written last, so a directory a crashed run
/// left without it may be written again; a second writer of the same directory at the same time is
/// refused (flock). Throws std::runtime_error naming the file or the OpenSSL step that failed.
void write_security_dir(const Plan& plan, const std::filesystem::path& dir);

}  // namespace smcpc::security
