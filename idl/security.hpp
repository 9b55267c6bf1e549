#pragma once
// DDS Security for the swarm's participants (docs/security.md): each process
// joins a secured domain with its own identity from a `swarm pki init`
// directory, and Cyclone's built-in plugins authenticate it, check its
// permissions and encrypt what it sends.
#include <string>

namespace swarm::dds {

// The files of one identity in a `swarm pki init` directory.
struct IdentityFiles {
  std::string identity_ca, certificate, private_key;  // authentication
  std::string permissions_ca, governance, permissions;  // access control
};

// DIR/ca/identity_ca.pem, DIR/<identity>/cert.pem, … as absolute paths.
IdentityFiles identity_files(const std::string& pki_dir, const std::string& identity);

// The identity name of the agent process hosting UAVs first .. last:
// "agent-<first>" (hosted UAVs share one identity and one permission set).
std::string agent_identity(int first_uav);

// Checks an identity's files, those a secured domain would otherwise refuse
// with no name attached: every file present, the certificate issued by the
// identity CA and valid now, the key its own, and the governance and
// permissions documents signed by the permissions CA. Throws
// std::runtime_error naming the file and the reason.
void check_identity(const std::string& pki_dir, const std::string& identity);

// check_identity, then every participant this process creates afterwards
// joins with that identity.
void use_identity(const std::string& pki_dir, const std::string& identity);

// The identity set by use_identity ("" when the domain is not secured).
const std::string& current_identity();

// The directory of Cyclone's security plugins (libdds_security_auth.so …):
// beside libddsc, or in Debian's libddsc0debian/ there. Throws when absent.
std::string security_plugin_directory();

}  // namespace swarm::dds
