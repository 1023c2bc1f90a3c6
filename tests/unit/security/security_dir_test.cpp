// lib/security's directory, checked with libcrypto itself the way the DDS
// vendors read it: certificates against ca.pem (X509_verify_cert), S/MIME
// documents with PKCS7_verify and PKCS7_TEXT under the default S/MIME purpose
// (as Fast DDS does), keys against their certificates, and the permissions
// granting exactly the plan. Each check has a counterpart that must fail
// (another CA, a changed byte), so a check that passes everything shows.

#include <gtest/gtest.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "../config/mini_json.hpp"
#include "smcpc/security/security_dir.hpp"

namespace smcpc::security {
namespace {

namespace fs = std::filesystem;

// ---- libcrypto, owned ------------------------------------------------------

template <auto Free>
struct Freer {
  template <typename T>
  void operator()(T* p) const noexcept {
    Free(p);
  }
};
using X509Ptr = std::unique_ptr<X509, Freer<X509_free>>;
using PkeyPtr = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY_free>>;
using BioPtr = std::unique_ptr<BIO, Freer<BIO_free_all>>;
using StorePtr = std::unique_ptr<X509_STORE, Freer<X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Freer<X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Freer<PKCS7_free>>;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return std::string(std::istreambuf_iterator<char>(in), {});
}

BioPtr bio_over(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

X509Ptr load_cert(const fs::path& p) {
  const std::string pem = read_file(p);
  X509Ptr cert(PEM_read_bio_X509(bio_over(pem).get(), nullptr, nullptr, nullptr));
  if (!cert) throw std::runtime_error("not a PEM certificate: " + p.string());
  return cert;
}

PkeyPtr load_key(const fs::path& p) {
  const std::string pem = read_file(p);
  PkeyPtr key(PEM_read_bio_PrivateKey(bio_over(pem).get(), nullptr, nullptr, nullptr));
  if (!key) throw std::runtime_error("not a PEM private key: " + p.string());
  return key;
}

StorePtr store_of(const fs::path& ca_pem) {
  StorePtr store(X509_STORE_new());
  X509Ptr ca = load_cert(ca_pem);
  X509_STORE_add_cert(store.get(), ca.get());  // takes its own reference
  return store;
}

bool verifies(X509_STORE* store, X509* cert) {
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (X509_STORE_CTX_init(ctx.get(), store, cert, nullptr) != 1) return false;
  const bool ok = X509_verify_cert(ctx.get()) == 1;
  ERR_clear_error();
  return ok;
}

// The RFC 2253 text both vendors make of a subject (Fast DDS also clears
// ASN1_STRFLGS_ESC_MSB; our names are ASCII, so the text is the same).
std::string rfc2253(const X509_NAME* name) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// The name's RDNs in certificate (DER) order, as "SN=value".
std::vector<std::string> rdns(const X509_NAME* name) {
  std::vector<std::string> out;
  for (int i = 0; i < X509_NAME_entry_count(name); ++i) {
    const X509_NAME_ENTRY* e = X509_NAME_get_entry(name, i);
    const ASN1_STRING* v = X509_NAME_ENTRY_get_data(e);
    out.push_back(std::string(OBJ_nid2sn(OBJ_obj2nid(X509_NAME_ENTRY_get_object(e)))) + "=" +
                  std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(v)),
                              static_cast<std::size_t>(ASN1_STRING_length(v))));
  }
  return out;
}

std::string utc_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

std::time_t time_of(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return -1;
  return timegm(&tm);
}

std::string serial_hex(X509* cert) {
  BIGNUM* bn = ASN1_INTEGER_to_BN(X509_get0_serialNumber(cert), nullptr);
  char* hex = BN_bn2hex(bn);
  std::string out = hex;
  OPENSSL_free(hex);
  BN_free(bn);
  return out;
}

// The signed content of an S/MIME file, verified as Fast DDS verifies it
// (store, default S/MIME purpose, PKCS7_TEXT), or nothing when it fails.
std::optional<std::string> smime_content(const std::string& smime, X509_STORE* store) {
  BioPtr in = bio_over(smime);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7 || !content) {
    ERR_clear_error();
    return std::nullopt;
  }
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content.get(), out.get(), PKCS7_TEXT) != 1) {
    ERR_clear_error();
    return std::nullopt;
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  std::string text(data, static_cast<std::size_t>(n));
  // S/MIME signs canonical text, CRLF line ends.
  std::string lf;
  for (const char c : text) {
    if (c != '\r') lf += c;
  }
  return lf;
}

// ---- XML, just enough ------------------------------------------------------

// The inner texts of every <tag>...</tag> (not nested in itself), in order.
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at)) {
    const std::size_t begin = at + open.size();
    const std::size_t end = xml.find(close, begin);
    if (end == std::string::npos) break;
    out.push_back(xml.substr(begin, end - begin));
    at = end + close.size();
  }
  return out;
}

std::string unescape(std::string text) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}};
  for (const auto& [entity, plain] : entities) {
    for (std::size_t at = text.find(entity); at != std::string::npos;
         at = text.find(entity, at + 1)) {
      text.replace(at, std::string(entity).size(), plain);
    }
  }
  return text;
}

// What one <publish> or <subscribe> grants.
struct Criteria {
  std::vector<std::string> topics;
  std::vector<std::string> partitions;
  bool operator==(const Criteria&) const = default;
};

Criteria criteria_of(const std::string& inner) {
  Criteria c;
  for (const std::string& t : elements(inner, "topic")) c.topics.push_back(unescape(t));
  for (const std::string& p : elements(inner, "partition")) c.partitions.push_back(unescape(p));
  return c;
}

// ---- the plan under test ---------------------------------------------------

constexpr int kDomain = 77;
constexpr const char* kSubjectKey = "a subject key, 16+ characters";

Plan test_plan() {
  Plan plan;
  plan.domain_id = kDomain;
  plan.valid_years = 10;
  plan.members = {
      {"cloud-node/A", {{"pose", {"run-1/*"}}, {"status", {}}}, {{"command", {}}, {"pose", {}}}},
      {"plant", {{"truth", {}}, {"status", {}}}, {{"actuation", {"a", "b"}}}},
      // XML and JSON specials in names: they must come back as they went in.
      {"odd \"id\"\\x", {{"t<&>\"'", {"p&q"}}}, {}},
  };
  plan.subject_key = kSubjectKey;
  plan.secrets = {{"names.key", "0123\n"}, {"devices.keys", "A 99\n"}};
  return plan;
}

class SecurityDir : public testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = testing::TempDir() + "smcpc_security_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    tmp_ = pattern;
    dir_ = tmp_ / "run";
  }
  void TearDown() override { fs::remove_all(tmp_); }

  fs::path tmp_;
  fs::path dir_;
};

// ---- names -----------------------------------------------------------------

TEST(SecurityNames, SlotReplacesSlashes) {
  EXPECT_EQ(slot_of("cloud-node/A"), "cloud-node.A");
  EXPECT_EQ(slot_of("a/b/c"), "a.b.c");
  EXPECT_EQ(slot_of("plant"), "plant");
}

TEST(SecurityNames, SubjectIsTheKeyedDigestOfTheIdAndStable) {
  const std::string s = subject_of("cloud-node/A", kSubjectKey);
  // "CN=smcpc-" + 16 lowercase hex digits + ",O=smcpc"
  ASSERT_EQ(s.size(), 9u + 16u + 8u) << s;
  EXPECT_EQ(s.substr(0, 9), "CN=smcpc-");
  EXPECT_EQ(s.substr(25), ",O=smcpc");
  EXPECT_EQ(s.find_first_not_of("0123456789abcdef", 9), 25u) << s;
  EXPECT_EQ(s, subject_of("cloud-node/A", kSubjectKey));
  EXPECT_NE(s, subject_of("cloud-node/B", kSubjectKey));
  EXPECT_NE(s, subject_of("cloud-node.A", kSubjectKey));
  // Another key, another name: without the key, the ids a topology would
  // use cannot be tried against a certificate seen in a handshake.
  EXPECT_NE(s, subject_of("cloud-node/A", std::string(kSubjectKey) + "x"));
  EXPECT_EQ(s.find("cloud"), std::string::npos);  // opaque: the id is not in it

  // The first 8 bytes of HMAC-SHA256(key, "cloud-node/A"), computed here.
  const std::string id = "cloud-node/A";
  const std::string key = kSubjectKey;
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  ASSERT_NE(HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
                 reinterpret_cast<const unsigned char*>(id.data()), id.size(), md, &n),
            nullptr);
  char hex[17];
  for (int i = 0; i < 8; ++i) std::snprintf(hex + 2 * i, 3, "%02x", md[i]);
  EXPECT_EQ(s, std::string("CN=smcpc-") + hex + ",O=smcpc");
}

TEST(SecurityNames, IdentityFilesAreAbsoluteAndInTheLayout) {
  const IdentityFiles f = identity_files("some/dir", "cloud-node/A");
  const fs::path root = fs::current_path() / "some/dir";
  EXPECT_EQ(f.identity_ca, root / "ca.pem");
  EXPECT_EQ(f.permissions_ca, root / "ca.pem");
  EXPECT_EQ(f.governance, root / "governance.p7s");
  EXPECT_EQ(f.identity_certificate, root / "cloud-node.A/identity.pem");
  EXPECT_EQ(f.private_key, root / "cloud-node.A/identity.key");
  EXPECT_EQ(f.permissions, root / "cloud-node.A/permissions.p7s");
  for (const fs::path& p :
       {f.identity_ca, f.identity_certificate, f.private_key, f.governance, f.permissions}) {
    EXPECT_TRUE(p.is_absolute()) << p;
  }
}

// ---- certificates and keys -------------------------------------------------

TEST_F(SecurityDir, EveryIdentityVerifiesAgainstTheCaAndNoOther) {
  const Plan plan = test_plan();
  const std::time_t before = std::time(nullptr);
  write_security_dir(plan, dir_);
  // A second CA, in a directory of its own: nothing of ours may verify there.
  write_security_dir(plan, tmp_ / "other");
  const std::time_t after = std::time(nullptr);

  X509Ptr ca = load_cert(dir_ / "ca.pem");
  EXPECT_EQ(rfc2253(X509_get_subject_name(ca.get())), "CN=smcpc-ca,O=smcpc");
  EXPECT_EQ(X509_check_ca(ca.get()), 1);
  const uint32_t ca_usage = X509_get_key_usage(ca.get());
  EXPECT_TRUE(ca_usage & KU_KEY_CERT_SIGN);
  EXPECT_TRUE(ca_usage & KU_CRL_SIGN);
  EXPECT_TRUE(ca_usage & KU_DIGITAL_SIGNATURE);  // it signs the S/MIME documents
  EXPECT_EQ(X509_check_private_key(ca.get(), load_key(dir_ / "ca.key").get()), 1);

  const StorePtr store = store_of(dir_ / "ca.pem");
  const StorePtr other = store_of(tmp_ / "other" / "ca.pem");
  std::set<std::string> serials{serial_hex(ca.get())};
  for (const Member& m : plan.members) {
    SCOPED_TRACE(m.id);
    const IdentityFiles f = identity_files(dir_, m.id);
    X509Ptr cert = load_cert(f.identity_certificate);
    EXPECT_TRUE(verifies(store.get(), cert.get()));
    EXPECT_FALSE(verifies(other.get(), cert.get()));
    EXPECT_FALSE(verifies(
        store.get(), load_cert(identity_files(tmp_ / "other", m.id).identity_certificate).get()));

    // Subject: the RFC 2253 text is subject_of(id), which is O then CN in
    // the certificate itself.
    const X509_NAME* subject = X509_get_subject_name(cert.get());
    const std::string expected = subject_of(m.id, plan.subject_key);
    EXPECT_EQ(rfc2253(subject), expected);
    const std::string cn = expected.substr(3, expected.find(',') - 3);
    EXPECT_EQ(rdns(subject), (std::vector<std::string>{"O=smcpc", "CN=" + cn}));
    EXPECT_EQ(X509_NAME_cmp(X509_get_issuer_name(cert.get()), X509_get_subject_name(ca.get())), 0);
    EXPECT_EQ(X509_check_ca(cert.get()), 0);

    // EC P-256, signed ECDSA-SHA256 (the only EC signature Fast DDS takes).
    PkeyPtr key = load_key(f.private_key);
    EXPECT_EQ(X509_check_private_key(cert.get(), key.get()), 1);
    char group[64] = {};
    ASSERT_EQ(EVP_PKEY_get_group_name(key.get(), group, sizeof group, nullptr), 1);
    EXPECT_STREQ(group, "prime256v1");
    EXPECT_EQ(X509_get_signature_nid(cert.get()), NID_ecdsa_with_SHA256);
    // ... and not the key of another member.
    const IdentityFiles other_member =
        identity_files(dir_, m.id == "plant" ? "cloud-node/A" : "plant");
    EXPECT_EQ(X509_check_private_key(cert.get(), load_key(other_member.private_key).get()), 0);
    ERR_clear_error();

    // notBefore an hour before the write, notAfter ten calendar years after
    // the write (same month, day and time).
    const std::time_t not_before = time_of(X509_get0_notBefore(cert.get()));
    EXPECT_GE(not_before, before - 3600);
    EXPECT_LE(not_before, after - 3600);
    std::tm end{};
    const std::time_t written = not_before + 3600;
    gmtime_r(&written, &end);
    end.tm_year += 10;
    EXPECT_EQ(time_of(X509_get0_notAfter(cert.get())), timegm(&end));

    EXPECT_TRUE(serials.insert(serial_hex(cert.get())).second) << "serial repeats";
  }
}

TEST_F(SecurityDir, KeysAreOwnerOnlyWhateverTheUmask) {
  const mode_t saved = umask(0);  // the loosest: the keys must still be 0600
  write_security_dir(test_plan(), dir_);
  umask(saved);
  const auto mode = [](const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(stat(p.c_str(), &st), 0) << p;
    return st.st_mode & 07777;
  };
  EXPECT_EQ(mode(dir_ / "ca.key"), 0600u);
  EXPECT_EQ(mode(dir_ / "ca.pem"), 0644u);
  for (const Member& m : test_plan().members) {
    const IdentityFiles f = identity_files(dir_, m.id);
    EXPECT_EQ(mode(f.private_key), 0600u) << m.id;
    EXPECT_EQ(mode(f.identity_certificate), 0644u) << m.id;
  }
  // No temporary file is left behind.
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

// ---- signed documents ------------------------------------------------------

TEST_F(SecurityDir, SignedDocumentsVerifyInTextFormAgainstTheCaOnly) {
  const Plan plan = test_plan();
  write_security_dir(plan, dir_);
  write_security_dir(plan, tmp_ / "other");
  const StorePtr store = store_of(dir_ / "ca.pem");
  const StorePtr other = store_of(tmp_ / "other" / "ca.pem");

  std::vector<std::pair<fs::path, fs::path>> documents = {
      {dir_ / "governance.p7s", dir_ / "governance.xml"}};
  for (const Member& m : plan.members) {
    const IdentityFiles f = identity_files(dir_, m.id);
    documents.emplace_back(f.permissions, f.permissions.parent_path() / "permissions.xml");
  }
  for (const auto& [p7s, xml] : documents) {
    SCOPED_TRACE(p7s.string());
    const std::string smime = read_file(p7s);
    // The text form of `openssl smime -sign -text`: a multipart/signed whose
    // signed part is declared text/plain (PKCS7_TEXT verification needs it).
    EXPECT_NE(smime.find("Content-Type: multipart/signed"), std::string::npos);
    EXPECT_NE(smime.find("Content-Type: text/plain"), std::string::npos);
    const std::optional<std::string> content = smime_content(smime, store.get());
    ASSERT_TRUE(content.has_value());
    EXPECT_EQ(*content, read_file(xml));
    EXPECT_NE(content->find("<dds "), std::string::npos);

    EXPECT_FALSE(smime_content(smime, other.get()).has_value());
    // One character of the signed XML changed: the signature must not hold.
    std::string tampered = smime;
    const std::size_t at = tampered.find("<dds ");
    ASSERT_NE(at, std::string::npos);
    tampered[at + 1] = 'D';
    EXPECT_FALSE(smime_content(tampered, store.get()).has_value());
  }
}

TEST_F(SecurityDir, GovernanceProtectsEverythingInSchemaOrder) {
  write_security_dir(test_plan(), dir_);
  const std::string xml = read_file(dir_ / "governance.xml");
  EXPECT_EQ(elements(xml, "id"), std::vector<std::string>{std::to_string(kDomain)});
  // Fast DDS parses these in the XSD's order: each must follow the last.
  const std::vector<std::string> in_order = {
      "<domain_access_rules>",
      "<domain_rule>",
      "<domains><id>77</id></domains>",
      "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
      "<enable_join_access_control>true</enable_join_access_control>",
      "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
      "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
      "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>",
      "<topic_access_rules>",
      "<topic_rule>",
      "<topic_expression>*</topic_expression>",
      "<enable_discovery_protection>true</enable_discovery_protection>",
      "<enable_liveliness_protection>true</enable_liveliness_protection>",
      "<enable_read_access_control>true</enable_read_access_control>",
      "<enable_write_access_control>true</enable_write_access_control>",
      "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>",
      "<data_protection_kind>ENCRYPT</data_protection_kind>",
      "</topic_rule>",
  };
  std::size_t at = 0;
  for (const std::string& piece : in_order) {
    const std::size_t found = xml.find(piece, at);
    ASSERT_NE(found, std::string::npos) << piece << " missing or out of order";
    at = found + piece.size();
  }
  EXPECT_NE(xml.find("omg_shared_ca_governance.xsd"), std::string::npos);
  EXPECT_EQ(elements(xml, "topic_rule").size(), 1u);
}

TEST_F(SecurityDir, PermissionsGrantExactlyThePlan) {
  const Plan plan = test_plan();
  write_security_dir(plan, dir_);
  for (const Member& m : plan.members) {
    SCOPED_TRACE(m.id);
    const IdentityFiles f = identity_files(dir_, m.id);
    const std::string xml = read_file(f.permissions.parent_path() / "permissions.xml");
    X509Ptr cert = load_cert(f.identity_certificate);

    const std::vector<std::string> grants = elements(xml, "permissions");
    ASSERT_EQ(grants.size(), 1u);
    EXPECT_EQ(elements(xml, "subject_name"),
              std::vector<std::string>{rfc2253(X509_get_subject_name(cert.get()))});
    EXPECT_EQ(elements(xml, "not_before"),
              std::vector<std::string>{utc_text(X509_get0_notBefore(cert.get()))});
    EXPECT_EQ(elements(xml, "not_after"),
              std::vector<std::string>{utc_text(X509_get0_notAfter(cert.get()))});
    EXPECT_EQ(xml.find("deny_rule"), std::string::npos);

    // <default>DENY</default> once, after the last rule.
    EXPECT_EQ(elements(xml, "default"), std::vector<std::string>{"DENY"});
    EXPECT_GT(xml.find("<default>"), xml.rfind("</allow_rule>"));

    // Rule by rule: one domain, one topic, its publish then its subscribe.
    std::map<std::string, std::pair<std::optional<Criteria>, std::optional<Criteria>>> granted;
    for (const std::string& rule : elements(xml, "allow_rule")) {
      EXPECT_EQ(elements(rule, "id"), std::vector<std::string>{std::to_string(kDomain)});
      const std::vector<std::string> pub = elements(rule, "publish");
      const std::vector<std::string> sub = elements(rule, "subscribe");
      ASSERT_LE(pub.size(), 1u);
      ASSERT_LE(sub.size(), 1u);
      ASSERT_FALSE(pub.empty() && sub.empty());
      if (!pub.empty() && !sub.empty()) {
        EXPECT_LT(rule.find("<publish>"), rule.find("<subscribe>"));
      }
      std::set<std::string> topics;
      std::optional<Criteria> p, s;
      for (const auto& [inner, c] : {std::pair{&pub, &p}, std::pair{&sub, &s}}) {
        if (inner->empty()) continue;
        *c = criteria_of(inner->front());
        ASSERT_EQ((*c)->topics.size(), 1u);
        topics.insert((*c)->topics[0]);
        // <partitions> only with partitions: an empty one would match nothing.
        if ((*c)->partitions.empty()) {
          EXPECT_EQ(inner->front().find("<partitions>"), std::string::npos);
        }
      }
      ASSERT_EQ(topics.size(), 1u) << "one topic per rule";
      EXPECT_TRUE(granted.emplace(*topics.begin(), std::make_pair(p, s)).second)
          << "a second rule for " << *topics.begin();
    }

    std::map<std::string, std::pair<std::optional<Criteria>, std::optional<Criteria>>> expected;
    for (const TopicGrant& g : m.publish)
      expected[g.topic].first = Criteria{{g.topic}, g.partitions};
    for (const TopicGrant& g : m.subscribe) {
      expected[g.topic].second = Criteria{{g.topic}, g.partitions};
    }
    EXPECT_EQ(granted, expected);

    // The signed copy is this document.
    const StorePtr store = store_of(dir_ / "ca.pem");
    EXPECT_EQ(smime_content(read_file(f.permissions), store.get()), xml);
  }
}

// ---- the directory as a whole ----------------------------------------------

TEST_F(SecurityDir, IdentitiesJsonListsEveryMember) {
  const Plan plan = test_plan();
  write_security_dir(plan, dir_);
  const std::optional<config::test::Json> doc =
      config::test::JsonReader(read_file(dir_ / "identities.json")).read();
  ASSERT_TRUE(doc.has_value()) << "not valid JSON";
  const config::test::Json* domain = doc->member("domain_id");
  ASSERT_NE(domain, nullptr);
  EXPECT_EQ(domain->number, kDomain);
  const config::test::Json* processes = doc->member("processes");
  ASSERT_NE(processes, nullptr);
  ASSERT_EQ(processes->members.size(), plan.members.size());
  for (const Member& m : plan.members) {
    SCOPED_TRACE(m.id);
    const config::test::Json* p = processes->member(m.id);
    ASSERT_NE(p, nullptr);
    ASSERT_NE(p->member("slot"), nullptr);
    ASSERT_NE(p->member("subject"), nullptr);
    EXPECT_EQ(p->member("slot")->text, slot_of(m.id));
    EXPECT_EQ(p->member("subject")->text, subject_of(m.id, plan.subject_key));
    EXPECT_TRUE(fs::is_directory(dir_ / slot_of(m.id)));
  }
}

TEST_F(SecurityDir, ASecondWriteIsRefusedAndChangesNothing) {
  write_security_dir(test_plan(), dir_);
  const std::string ca = read_file(dir_ / "ca.pem");
  const std::string key = read_file(identity_files(dir_, "plant").private_key);
  try {
    write_security_dir(test_plan(), dir_);
    FAIL() << "a second write was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ca.pem"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(dir_ / "ca.pem"), ca);
  EXPECT_EQ(read_file(identity_files(dir_, "plant").private_key), key);
}

TEST_F(SecurityDir, ADirectoryWithoutCaPemIsWrittenAgain) {
  // What a run that died before its last file leaves: everything but ca.pem.
  write_security_dir(test_plan(), dir_);
  fs::remove(dir_ / "ca.pem");
  write_security_dir(test_plan(), dir_);
  const StorePtr store = store_of(dir_ / "ca.pem");
  EXPECT_TRUE(
      verifies(store.get(), load_cert(identity_files(dir_, "plant").identity_certificate).get()));
}

TEST_F(SecurityDir, BadPlansAreRefusedBeforeAnythingIsWritten) {
  const auto refused = [&](const Plan& plan, const std::string& why) {
    SCOPED_TRACE(why);
    EXPECT_THROW(write_security_dir(plan, dir_), std::runtime_error);
    EXPECT_FALSE(fs::exists(dir_));
  };
  Plan p = test_plan();
  p.domain_id = 233;
  refused(p, "domain id past the RTPS port range");
  p = test_plan();
  p.domain_id = -1;
  refused(p, "negative domain id");
  p = test_plan();
  p.valid_years = 0;
  refused(p, "no validity");
  p = test_plan();
  p.members.push_back({"cloud-node.A", {{"x", {}}}, {}});
  refused(p, "two ids, one slot");
  p = test_plan();
  p.members.push_back({"idle", {}, {}});
  refused(p, "a member granted nothing");
  p = test_plan();
  p.members[0].publish.push_back({"pose", {"other"}});
  refused(p, "a topic granted twice in one direction");
  p = test_plan();
  p.members.push_back({"..", {{"x", {}}}, {}});
  refused(p, "an id naming the parent directory");
  p = test_plan();
  p.members[1].subscribe.push_back({"", {}});
  refused(p, "an empty topic");
  p = test_plan();
  p.subject_key = "0123456789abcde";
  refused(p, "a subject key of 15 characters");
  for (const char* name :
       {"", ".hidden", "../up", "a/b", "ca.key", "governance.p7s", "plant", "names.key"}) {
    p = test_plan();
    p.secrets.push_back({name, "x"});
    refused(p, std::string("a secret named \"") + name + "\"");
  }
}

TEST_F(SecurityDir, SecretsAreWrittenOwnerOnlyBeforeCaPem) {
  Plan plan = test_plan();
  write_security_dir(plan, dir_);
  for (const SecretFile& secret : plan.secrets) {
    SCOPED_TRACE(secret.name);
    EXPECT_EQ(read_file(dir_ / secret.name), secret.content);
    struct stat st {};
    ASSERT_EQ(::stat((dir_ / secret.name).c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
  }
  // A directory a crash left before ca.pem holds its secrets from the
  // first try, and a second try replaces them with its own.
  fs::remove(dir_ / "ca.pem");
  plan.secrets[0].content = "4567\n";
  write_security_dir(plan, dir_);
  EXPECT_EQ(read_file(dir_ / "names.key"), "4567\n");
}

}  // namespace
}  // namespace smcpc::security
