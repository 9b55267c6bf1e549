#include "idl/security.hpp"

#include <dds/dds.h>
#include <dlfcn.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "idl/security_detail.hpp"
#include "idl/topics.hpp"

namespace swarm::dds {

namespace {

namespace fs = std::filesystem;

struct Identity {
  std::string name;
  IdentityFiles files;
  std::string plugins;
};

Identity& identity() {
  static Identity current;
  return current;
}

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void refuse(const std::string& file, const std::string& why) {
  throw std::runtime_error("security: " + file + ": " + why);
}

// OpenSSL's reason for the last failure, and its queue cleared.
std::string openssl_reason() {
  std::string reason;
  while (const unsigned long code = ERR_get_error()) {
    const char* text = ERR_reason_error_string(code);
    if (text) reason = text;  // the last is the innermost cause
  }
  return reason.empty() ? "not understood" : reason;
}

Bio open(const std::string& file) {
  if (!fs::is_regular_file(file)) refuse(file, "missing (make the identities with `swarm pki init DIR`)");
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) refuse(file, "cannot be read");
  return bio;
}

Cert read_certificate(const std::string& file) {
  Bio bio = open(file);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) refuse(file, "not a PEM certificate (" + openssl_reason() + ")");
  return cert;
}

Store trusting(const std::string& ca_file) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), read_certificate(ca_file).get()) != 1)
    refuse(ca_file, "cannot be used as a CA (" + openssl_reason() + ")");
  return store;
}

// The certificate chains to the CA and is valid now (X509_verify_cert checks
// the dates: "certificate has expired", "certificate is not yet valid").
void check_certificate(const std::string& file, const std::string& ca_file) {
  const Cert cert = read_certificate(file);
  const Store store = trusting(ca_file);
  StoreContext context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(context.get()) != 1)
    refuse(file, std::string(X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get()))) +
                     " (checked against " + ca_file + ")");
}

void check_private_key(const std::string& file, const std::string& certificate) {
  Bio bio = open(file);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) refuse(file, "not a PEM private key (" + openssl_reason() + ")");
  if (X509_check_private_key(read_certificate(certificate).get(), key.get()) != 1)
    refuse(file, "is not the key of " + certificate);
}

// An S/MIME document signed by the CA: a plain XML file is "not signed", a
// changed one fails its digest.
void check_signed(const std::string& file, const std::string& ca_file) {
  Bio bio = open(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  Bio content_owner(content);
  if (!p7) refuse(file, "not signed: not an S/MIME document (" + openssl_reason() + ")");
  const Store store = trusting(ca_file);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), 0) != 1)
    refuse(file, "its signature does not verify against " + ca_file + " (" + openssl_reason() + ")");
}

// Cyclone warns "Remote secure participant … not allowed" when another
// process's discovery message reaches this one while its own participant is
// still being created (no local participant to match it yet); the next
// announcement succeeds. Every secured process does this once or twice at
// start-up, so in the first seconds that warning is dropped; afterwards it
// passes, as it then means a participant was refused.
constexpr auto kStartupQuiet = std::chrono::seconds(5);
std::chrono::steady_clock::time_point quiet_until;

void filtered_log(void*, const dds_log_data_t* data) {
  const std::string text(data->message, data->size);
  if (std::chrono::steady_clock::now() < quiet_until && text.find("Remote secure participant") != std::string::npos &&
      text.find("not allowed") != std::string::npos)
    return;
  std::fwrite(text.data(), 1, text.size(), stderr);
  if (text.empty() || text.back() != '\n') std::fputc('\n', stderr);
}

}  // namespace

IdentityFiles identity_files(const std::string& pki_dir, const std::string& name) {
  const fs::path root = fs::absolute(pki_dir);
  const fs::path own = root / name;
  return {(root / "ca" / "identity_ca.pem").string(),    (own / "cert.pem").string(),
          (own / "key.pem").string(),                     (root / "ca" / "permissions_ca.pem").string(),
          (root / "governance.p7s").string(),             (own / "permissions.p7s").string()};
}

std::string agent_identity(int first_uav) { return "agent-" + std::to_string(first_uav); }

std::string security_plugin_directory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) == 0 || !info.dli_fname)
    throw std::runtime_error("security: cannot find where libddsc is loaded from");
  const fs::path beside = fs::path(info.dli_fname).parent_path();
  for (const fs::path& dir : {beside, beside / "libddsc0debian"})
    if (fs::exists(dir / "libdds_security_auth.so")) return dir.string();
  throw std::runtime_error("security: Cyclone DDS's security plugins (libdds_security_auth.so) are neither in " +
                           beside.string() + " nor in " + (beside / "libddsc0debian").string());
}

void check_identity(const std::string& pki_dir, const std::string& name) {
  if (!fs::is_directory(pki_dir))
    throw std::runtime_error("security: " + pki_dir + " is not a directory (make it with `swarm pki init " + pki_dir +
                             "`)");
  if (!fs::is_directory(fs::path(pki_dir) / name))
    throw std::runtime_error("security: " + pki_dir + " has no identity '" + name +
                             "' (swarm pki init makes one per role and agent process: --uavs, --uavs-per-agent)");
  const IdentityFiles f = identity_files(pki_dir, name);
  check_certificate(f.identity_ca, f.identity_ca);
  check_certificate(f.certificate, f.identity_ca);
  check_private_key(f.private_key, f.certificate);
  check_certificate(f.permissions_ca, f.permissions_ca);
  check_signed(f.governance, f.permissions_ca);
  check_signed(f.permissions, f.permissions_ca);
}

void use_identity(const std::string& pki_dir, const std::string& name) {
  if (naming() == Naming::kRos2)
    throw std::invalid_argument("DDS Security and ROS 2 names do not go together here: the permissions swarm pki "
                                "signs name our topics and partitions (docs/security.md), and ROS 2 names fold the "
                                "partitions into the topics' names");
  check_identity(pki_dir, name);
  identity() = {name, identity_files(pki_dir, name), security_plugin_directory()};
  quiet_until = std::chrono::steady_clock::now() + kStartupQuiet;
  dds_set_log_sink(&filtered_log, nullptr);
}

const std::string& current_identity() { return identity().name; }

void apply_identity(dds_qos_t* qos) {
  const Identity& id = identity();
  if (id.name.empty()) return;
  const auto set = [&](const char* key, const std::string& value) { dds_qset_prop(qos, key, value.c_str()); };
  const auto plugin = [&](const char* area, const std::string& library, const std::string& init,
                          const std::string& finalize) {
    const std::string prefix = std::string("dds.sec.") + area + ".library.";
    set((prefix + "path").c_str(), id.plugins + "/lib" + library + ".so");
    set((prefix + "init").c_str(), init);
    set((prefix + "finalize").c_str(), finalize);
  };
  plugin("auth", "dds_security_auth", "init_authentication", "finalize_authentication");
  plugin("crypto", "dds_security_crypto", "init_crypto", "finalize_crypto");
  plugin("access", "dds_security_ac", "init_access_control", "finalize_access_control");
  set("dds.sec.auth.identity_ca", "file:" + id.files.identity_ca);
  set("dds.sec.auth.identity_certificate", "file:" + id.files.certificate);
  set("dds.sec.auth.private_key", "file:" + id.files.private_key);
  set("dds.sec.access.permissions_ca", "file:" + id.files.permissions_ca);
  set("dds.sec.access.governance", "file:" + id.files.governance);
  set("dds.sec.access.permissions", "file:" + id.files.permissions);
}

}  // namespace swarm::dds
