#pragma once
// DDS-Security as ROS 2 sets it up (SROS2): a keystore of enclaves, each with an identity
// certificate and key signed by the identity CA, and a governance and a permissions
// document signed (S/MIME, as `openssl smime -sign` writes) by the permissions CA.
//
//   KEYSTORE/public/{ca,identity_ca,permissions_ca}.cert.pem
//   KEYSTORE/private/{ca,identity_ca,permissions_ca}.key.pem
//   KEYSTORE/enclaves/governance.{xml,p7s}
//   KEYSTORE/enclaves/ENCLAVE/{cert,key}.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
//                             governance.p7s, permissions.{xml,p7s}
//
// Every participant follows ROS 2's variables: ROS_SECURITY_ENABLE=true turns it on,
// ROS_SECURITY_KEYSTORE names the keystore, ROS_SECURITY_ENCLAVE_OVERRIDE the enclave
// (default "/": the files directly in KEYSTORE/enclaves), and ROS_SECURITY_STRATEGY says
// what a missing enclave means: Enforce stops the node; Permissive (the default, as in
// ROS 2) runs it without security and says so on stderr, never silently. A file that is
// there but does not hold (an expired or foreign certificate, a document whose signature
// does not verify) stops the node in either strategy, with one line naming the file.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace follow::dds {

struct SecurityFiles {
  std::filesystem::path identity_ca, certificate, private_key, permissions_ca, governance, permissions;
  /// The participant properties of Fast DDS's builtin plugins (PKI-DH, Access-Permissions,
  /// AES-GCM-GMAC) for these files.
  std::map<std::string, std::string> properties() const;
};

/// The files of `enclave` in `keystore`, each checked: present, certificates parse and
/// are valid now, the identity certificate is signed by the identity CA, the private key
/// is the certificate's, governance and permissions verify against the permissions CA.
/// Throws ConfigError "FILE: what is wrong".
SecurityFiles check_enclave(const std::filesystem::path& keystore, const std::string& enclave);

/// True when ROS_SECURITY_ENABLE=true (as ROS 2 reads it: that text alone turns it on).
bool security_enabled();

/// What the environment asks for (the ROS_SECURITY_* variables above): nothing when
/// security is off, or off by Permissive for lack of the enclave's files; the checked
/// files otherwise. Throws ConfigError naming the variable or file.
std::optional<SecurityFiles> security_from_environment(const std::string& node);

struct KeystoreOptions {
  std::vector<std::string> enclaves = {"/"};
  /// Validity of the certificates and permissions, from an hour ago.
  double days = 3650;
  /// Domains the permissions grant (ROS 2's range).
  int min_domain = 0, max_domain = 232;
};

/// Creates a keystore at `dir` (it must not exist, or be empty): one CA as identity and
/// permissions CA, governance that admits only authenticated participants and encrypts
/// discovery and data, and per enclave a P-256 identity and permissions to publish and
/// subscribe every topic. Throws std::runtime_error naming what failed.
void create_keystore(const std::filesystem::path& dir, const KeystoreOptions& options = {});
/// Adds an enclave to an existing keystore (signed by its CA).
void create_enclave(const std::filesystem::path& keystore, const std::string& enclave, const KeystoreOptions& options = {});

}  // namespace follow::dds
