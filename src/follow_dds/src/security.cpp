#include "follow_dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <system_error>

#include "follow_dds/errors.hpp"

namespace follow::dds {
namespace fs = std::filesystem;

namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Name = std::unique_ptr<X509_NAME, Deleter<X509_NAME, X509_NAME_free>>;

// OpenSSL's last error, as text.
std::string ssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char b[256];
  ERR_error_string_n(e, b, sizeof b);
  return b;
}

[[noreturn]] void bad(const fs::path& file, const std::string& what) { throw ConfigError(file.string() + ": " + what); }

Bio open_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) bad(file, "missing");
  Bio b(BIO_new_file(file.c_str(), "r"));
  if (!b) bad(file, "cannot be read");
  return b;
}

Cert read_cert(const fs::path& file) {
  Bio b = open_file(file);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) bad(file, "not a PEM certificate (" + ssl_error() + ")");
  if (X509_cmp_current_time(X509_get0_notBefore(c.get())) > 0) bad(file, "the certificate is not valid yet");
  if (X509_cmp_current_time(X509_get0_notAfter(c.get())) < 0) bad(file, "the certificate has expired");
  return c;
}

Key read_key(const fs::path& file) {
  Bio b = open_file(file);
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) bad(file, "not a PEM private key (" + ssl_error() + ")");
  return k;
}

// A signed document (S/MIME) verified against `ca`; its content must be XML.
void verify_signed(const fs::path& file, X509* ca) {
  Bio b = open_file(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(b.get(), &content));
  Bio content_owner(content);
  if (!p7) bad(file, "not an S/MIME signed document (" + ssl_error() + ")");
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    bad(file, "its signature does not verify against the permissions CA (" + ssl_error() + ")");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  if (n <= 0 || std::string(data, static_cast<std::size_t>(n)).find("<dds") == std::string::npos)
    bad(file, "the signed content is not a DDS-Security XML document");
}

std::string file_uri(const fs::path& p) { return "file://" + fs::absolute(p).lexically_normal().string(); }

fs::path enclave_dir(const fs::path& keystore, const std::string& enclave) {
  if (enclave.empty() || enclave.front() != '/') throw ConfigError("enclave '" + enclave + "' must start with '/'");
  if (enclave == "/") return keystore / "enclaves";
  return keystore / "enclaves" / fs::path(enclave.substr(1));
}

}  // namespace

std::map<std::string, std::string> SecurityFiles::properties() const {
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file_uri(private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", file_uri(governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file_uri(permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

SecurityFiles check_enclave(const fs::path& keystore, const std::string& enclave) {
  const fs::path dir = enclave_dir(keystore, enclave);
  SecurityFiles f{dir / "identity_ca.cert.pem", dir / "cert.pem",       dir / "key.pem",
                  dir / "permissions_ca.cert.pem", dir / "governance.p7s", dir / "permissions.p7s"};
  const Cert identity_ca = read_cert(f.identity_ca);
  const Cert cert = read_cert(f.certificate);
  const Key key = read_key(f.private_key);
  const Cert permissions_ca = read_cert(f.permissions_ca);
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), identity_ca.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1)
    bad(f.certificate, std::string("not signed by the identity CA ") + f.identity_ca.string() + " (" +
                           X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  if (X509_check_private_key(cert.get(), key.get()) != 1) bad(f.private_key, "not the key of " + f.certificate.string());
  verify_signed(f.governance, permissions_ca.get());
  verify_signed(f.permissions, permissions_ca.get());
  return f;
}

bool security_enabled() {
  const char* enable = std::getenv("ROS_SECURITY_ENABLE");
  return enable != nullptr && std::string(enable) == "true";
}

std::optional<SecurityFiles> security_from_environment(const std::string& node) {
  if (!security_enabled()) return std::nullopt;
  const char* strategy_env = std::getenv("ROS_SECURITY_STRATEGY");
  const std::string strategy = strategy_env ? strategy_env : "Permissive";
  if (strategy != "Enforce" && strategy != "Permissive")
    throw ConfigError("ROS_SECURITY_STRATEGY=" + strategy + ": Enforce or Permissive");
  const char* keystore = std::getenv("ROS_SECURITY_KEYSTORE");
  if (keystore == nullptr || *keystore == '\0')
    throw ConfigError("ROS_SECURITY_ENABLE=true needs ROS_SECURITY_KEYSTORE to name a keystore");
  const char* override_env = std::getenv("ROS_SECURITY_ENCLAVE_OVERRIDE");
  const std::string enclave = override_env && *override_env ? override_env : "/";
  const fs::path dir = enclave_dir(keystore, enclave);
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || !fs::exists(dir / "cert.pem", ec)) {
    if (strategy == "Enforce")
      throw ConfigError(dir.string() + ": no enclave '" + enclave + "' in keystore " + keystore +
                        " (ROS_SECURITY_STRATEGY=Enforce)");
    std::fprintf(stderr, "%s: no enclave '%s' in keystore %s: running WITHOUT security (ROS_SECURITY_STRATEGY=%s)\n",
                 node.c_str(), enclave.c_str(), keystore, strategy.c_str());
    return std::nullopt;
  }
  return check_enclave(keystore, enclave);
}

// ---- Creating a keystore -------------------------------------------------------------

namespace {

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(p.string() + ": cannot write");
}

Key new_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) throw std::runtime_error("cannot make a P-256 key (" + ssl_error() + ")");
  return k;
}

void write_pem_key(const fs::path& p, EVP_PKEY* k) {
  Bio b(BIO_new_file(p.c_str(), "w"));
  if (!b || PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr) != 1)
    throw std::runtime_error(p.string() + ": cannot write the key (" + ssl_error() + ")");
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
}

void write_pem_cert(const fs::path& p, X509* c) {
  Bio b(BIO_new_file(p.c_str(), "w"));
  if (!b || PEM_write_bio_X509(b.get(), c) != 1)
    throw std::runtime_error(p.string() + ": cannot write the certificate (" + ssl_error() + ")");
}

// A certificate for `subject_cn` with `key`, signed by `issuer` (itself when null).
Cert make_cert(const std::string& subject_cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, double days,
               long serial) {
  Cert c(X509_new());
  X509_set_version(c.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(c.get()), serial);
  X509_gmtime_adj(X509_getm_notBefore(c.get()), -3600);
  X509_time_adj_ex(X509_getm_notAfter(c.get()), 0, static_cast<long>(days * 86400.0) - 3600, nullptr);
  X509_set_pubkey(c.get(), key);
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(subject_cn.c_str()), -1,
                             -1, 0);
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509V3_CTX v3;
  X509V3_set_ctx_nodb(&v3);
  X509V3_set_ctx(&v3, issuer ? issuer : c.get(), c.get(), nullptr, nullptr, 0);
  const char* constraints = issuer ? "critical,CA:FALSE" : "critical,CA:TRUE";
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &v3, NID_basic_constraints, constraints);
  if (ext) {
    X509_add_ext(c.get(), ext, -1);
    X509_EXTENSION_free(ext);
  }
  if (X509_sign(c.get(), issuer_key ? issuer_key : key, EVP_sha256()) == 0)
    throw std::runtime_error("cannot sign the certificate of " + subject_cn + " (" + ssl_error() + ")");
  return c;
}

// `xml` signed as `openssl smime -sign -text` signs it: a clear-signed S/MIME message.
void write_signed(const fs::path& p, const std::string& xml, X509* ca, EVP_PKEY* ca_key) {
  Bio in(BIO_new_mem_buf(xml.data(), static_cast<int>(xml.size())));
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), PKCS7_DETACHED | PKCS7_TEXT));
  if (!p7) throw std::runtime_error(p.string() + ": cannot sign (" + ssl_error() + ")");
  Bio again(BIO_new_mem_buf(xml.data(), static_cast<int>(xml.size())));
  Bio out(BIO_new_file(p.c_str(), "w"));
  if (!out || SMIME_write_PKCS7(out.get(), p7.get(), again.get(), PKCS7_DETACHED | PKCS7_TEXT) != 1)
    throw std::runtime_error(p.string() + ": cannot write (" + ssl_error() + ")");
}

std::string iso_time(double offset_days) {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()) +
                 static_cast<std::time_t>(offset_days * 86400.0);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  return b;
}

std::string governance_xml(const KeystoreOptions& o) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>)" + std::to_string(o.min_domain) + "</min><max>" + std::to_string(o.max_domain) + R"(</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(const std::string& enclave, const KeystoreOptions& o) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" + enclave + R"(">
      <subject_name>CN=)" + enclave + R"(</subject_name>
      <validity>
        <not_before>)" + iso_time(-1.0 / 24) + "</not_before>\n        <not_after>" + iso_time(o.days) + R"(</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>)" + std::to_string(o.min_domain) + "</min><max>" + std::to_string(o.max_domain) + R"(</max></id_range>
        </domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

}  // namespace

void create_keystore(const fs::path& dir, const KeystoreOptions& options) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
    throw std::runtime_error(dir.string() + ": a new keystore needs a new or empty directory");
  for (const char* sub : {"public", "private", "enclaves"}) fs::create_directories(dir / sub, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create (" + ec.message() + ")");
  const Key ca_key = new_key();
  const Cert ca = make_cert("follow_keystore_ca", ca_key.get(), nullptr, nullptr, options.days, 1);
  write_pem_cert(dir / "public" / "ca.cert.pem", ca.get());
  write_pem_key(dir / "private" / "ca.key.pem", ca_key.get());
  // As SROS2: one CA serves as identity and permissions CA, under both names.
  for (const char* role : {"identity_ca", "permissions_ca"}) {
    fs::create_symlink("ca.cert.pem", dir / "public" / (std::string(role) + ".cert.pem"));
    fs::create_symlink("ca.key.pem", dir / "private" / (std::string(role) + ".key.pem"));
  }
  const std::string governance = governance_xml(options);
  write_file(dir / "enclaves" / "governance.xml", governance);
  write_signed(dir / "enclaves" / "governance.p7s", governance, ca.get(), ca_key.get());
  for (const auto& e : options.enclaves) create_enclave(dir, e, options);
}

void create_enclave(const fs::path& keystore, const std::string& enclave, const KeystoreOptions& options) {
  const fs::path dir = enclave_dir(keystore, enclave);
  const Cert ca = read_cert(keystore / "public" / "permissions_ca.cert.pem");
  const Key ca_key = read_key(keystore / "private" / "permissions_ca.key.pem");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create (" + ec.message() + ")");
  if (fs::exists(dir / "cert.pem")) throw std::runtime_error(dir.string() + ": enclave '" + enclave + "' exists");
  const Key key = new_key();
  const Cert cert = make_cert(enclave, key.get(), ca.get(), ca_key.get(), options.days,
                              static_cast<long>(std::hash<std::string>{}(enclave) & 0x7fffffff) + 2);
  write_pem_cert(dir / "cert.pem", cert.get());
  write_pem_key(dir / "key.pem", key.get());
  for (const char* name : {"identity_ca.cert.pem", "permissions_ca.cert.pem"})
    fs::copy_file(keystore / "public" / name, dir / name, fs::copy_options::overwrite_existing);
  if (dir != keystore / "enclaves") {
    fs::copy_file(keystore / "enclaves" / "governance.p7s", dir / "governance.p7s", fs::copy_options::overwrite_existing);
  }
  const std::string permissions = permissions_xml(enclave, options);
  write_file(dir / "permissions.xml", permissions);
  write_signed(dir / "permissions.p7s", permissions, ca.get(), ca_key.get());
}

}  // namespace follow::dds
