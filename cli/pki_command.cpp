// `swarm pki init DIR`: the certificates and signed documents of a secured
// swarm domain (docs/security.md), made with the openssl command.
#include <sys/stat.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/launcher.hpp"
#include "cli/summary.hpp"
#include "idl/security.hpp"

namespace swarm::cli {

namespace {

namespace fs = std::filesystem;

// Where one role may read or write: topics (without the swarm_ prefix) in
// partitions ("" is the default partition).
struct Access {
  std::vector<std::string> topics, partitions;
};
struct Role {
  std::string name;
  std::vector<Access> publish, subscribe;
};

std::vector<std::string> uav_partitions(int first, int last) {
  std::vector<std::string> out;
  for (int k = first; k <= last; ++k) out.push_back("uav/" + std::to_string(k));
  return out;
}

// Least privilege, as each process uses the topics (docs/dds.md's topic
// table): only the simulator writes a UAV's partition, the map partition or
// the tick close, only the ground station writes claims, an agent reads only
// its UAVs' partitions and the map partition (the map's change and snapshots,
// the same for every UAV the channel reaches: sent once, not once a UAV).
std::vector<Role> roles(int uav_count, int per_agent) {
  std::vector<Role> out;
  out.push_back({"simulator",
                 {{{"scenario", "episode_start", "episode_report", "step_report", "view"}, {""}},
                  {{"tick_close"}, {"ground"}},
                  {{"sensor", "downlink"}, uav_partitions(0, uav_count - 1)},
                  {{"map_delta", "belief_snapshot"}, {"map"}}},
                 {{{"policy_ack", "action", "hello", "episode_report"}, {""}},
                  {{"uplink"}, {"air"}},
                  {{"claims", "belief_snapshot"}, {"ground"}}}});
  out.push_back({"ground-station",
                 {{{"claims", "belief_snapshot"}, {"ground"}}, {{"episode_report", "hello"}, {""}}},
                 {{{"tick_close", "uplink"}, {"ground"}}, {{"scenario"}, {""}}}});
  for (int first = 0; first < uav_count; first += per_agent) {
    const int last = std::min(uav_count, first + per_agent) - 1;
    out.push_back({dds::agent_identity(first),
                   {{{"action", "hello", "episode_report", "policy_ack"}, {""}}, {{"uplink"}, {"air"}}},
                   {{{"episode_start", "policy_command", "scenario"}, {""}},
                    {{"sensor", "downlink"}, uav_partitions(first, last)},
                    {{"map_delta", "belief_snapshot"}, {"map"}}}});
  }
  out.push_back({"viewer", {}, {{{"view"}, {""}}}});
  // swarm run itself, swarm policy and other tools that watch the run.
  out.push_back({"operator",
                 {{{"policy_command"}, {""}}},
                 {{{"episode_report", "policy_ack", "episode_start", "scenario", "hello", "step_report"}, {""}}}});
  return out;
}

std::string subject_of(const std::string& name) { return "CN=" + name + ",O=swarm-dds"; }

std::string xml_time(std::time_t t) {
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", std::gmtime(&t));
  return text;
}

std::string access_xml(const char* kind, const Access& a) {
  std::ostringstream x;
  x << "      <" << kind << ">\n        <topics>";
  for (const auto& t : a.topics) x << "<topic>swarm_" << t << "</topic>";
  x << "</topics>\n        <partitions>";
  for (const auto& p : a.partitions) x << "<partition>" << p << "</partition>";
  x << "</partitions>\n      </" << kind << ">\n";
  return x.str();
}

constexpr const char* kDomains = "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

std::string permissions_xml(const Role& role, std::time_t from, std::time_t to) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n    <grant name=\""
    << role.name << "\">\n      <subject_name>" << subject_of(role.name) << "</subject_name>\n"
    << "      <validity><not_before>" << xml_time(from) << "</not_before><not_after>" << xml_time(to)
    << "</not_after></validity>\n      <allow_rule>\n      " << kDomains << "\n";
  for (const auto& a : role.publish) x << access_xml("publish", a);
  for (const auto& a : role.subscribe) x << access_xml("subscribe", a);
  x << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return x.str();
}

// Authenticated participants only; discovery, liveliness and every topic's
// submessages and data encrypted; reading and writing checked on every topic.
std::string governance_xml() {
  return std::string(
             "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
             "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
             "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
             "  <domain_access_rules>\n    <domain_rule>\n      ") +
         kDomains +
         "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n      </topic_access_rules>\n    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
}

// Runs `openssl args…`, its output appended to `log`; throws with the log
// on failure.
void openssl(const std::vector<std::string>& args, const fs::path& log) {
  pid_t pid = -1;
  try {
    pid = spawn_with_output("openssl", args, log.string(), true);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (apt-get install openssl)");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream text(log);
    const std::string said((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
    throw std::runtime_error("openssl " + args.at(0) + " failed:\n" + said);
  }
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

const std::vector<std::string> kNewKey{"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"};

void make_ca(const fs::path& ca, const std::string& stem, const std::string& common_name, const fs::path& log) {
  openssl(concat({"req", "-x509"}, concat(kNewKey, {"-keyout", (ca / (stem + ".key")).string(), "-out",
                                                 (ca / (stem + ".pem")).string(), "-days", "3650", "-subj",
                                                 "/O=swarm-dds/CN=" + common_name})),
          log);
}

void sign(const fs::path& document, const fs::path& signed_document, const fs::path& ca, const fs::path& log) {
  openssl({"smime", "-sign", "-text", "-in", document.string(), "-out", signed_document.string(), "-signer",
           (ca / "permissions_ca.pem").string(), "-inkey", (ca / "permissions_ca.key").string()},
          log);
}

void make_identity(const fs::path& dir, const Role& role, int days, const fs::path& ca, const fs::path& log) {
  const fs::path own = dir / role.name;
  fs::create_directories(own);
  openssl(concat({"req", "-new"}, concat(kNewKey, {"-keyout", (own / "key.pem").string(), "-out",
                                                (own / "request.csr").string(), "-subj",
                                                "/O=swarm-dds/CN=" + role.name})),
          log);
  openssl({"x509", "-req", "-in", (own / "request.csr").string(), "-CA", (ca / "identity_ca.pem").string(), "-CAkey",
           (ca / "identity_ca.key").string(), "-CAcreateserial", "-days", std::to_string(days), "-out",
           (own / "cert.pem").string()},
          log);
  fs::remove(own / "request.csr");
  const std::time_t now = std::time(nullptr);
  write_text(own / "permissions.xml", permissions_xml(role, now - 3600, now + static_cast<std::time_t>(days) * 86400));
  sign(own / "permissions.xml", own / "permissions.p7s", ca, log);
}

int pki_init(const std::vector<std::string>& args) {
  std::string dir, uavs = "3", per_agent = "1", days = "365";
  bool force = false;
  ArgParser parser("swarm pki init DIR [options]",
                   "Makes what a secured run needs (swarm run --secure DIR, docs/security.md): an identity CA and a\n"
                   "permissions CA; one identity (key, certificate, signed permissions) per role: simulator,\n"
                   "ground-station, agent-K for the agent process whose first UAV is K, viewer, and operator (swarm\n"
                   "run itself, swarm policy); and the governance document, signed. Keys are written readable by\n"
                   "their owner only.");
  parser.positional("DIR", "where to write them", &dir);
  parser.option("--uavs", "N", "UAVs of the runs it will secure (default 3, the default scenario's fleet)", &uavs);
  parser.option("--uavs-per-agent", "P",
                "UAVs hosted by each agent process, as swarm run --uavs-per-agent (default 1)", &per_agent);
  parser.option("--days", "D", "how long the identities are valid (default 365)", &days);
  parser.flag("--force", "replace a PKI already in DIR", &force);
  if (!parser.parse(args)) return 0;
  const int uav_count = static_cast<int>(to_unsigned("--uavs", uavs, 1, 4096));
  const int hosted = static_cast<int>(to_unsigned("--uavs-per-agent", per_agent, 1, 4096));
  const int valid_days = static_cast<int>(to_unsigned("--days", days, 1, 36500));
  const fs::path root = fs::absolute(dir);
  if (fs::exists(root / "ca") && !force)
    throw UsageError(dir + " already holds a PKI (" + (root / "ca").string() + " exists); --force replaces it");
  if (force) fs::remove_all(root);
  const mode_t old_mask = umask(077);  // keys and everything else: the owner's only
  fs::create_directories(root / "ca");
  const fs::path ca = root / "ca", log = root / "openssl.log";
  make_ca(ca, "identity_ca", "swarm identity CA", log);
  make_ca(ca, "permissions_ca", "swarm permissions CA", log);
  write_text(root / "governance.xml", governance_xml());
  sign(root / "governance.xml", root / "governance.p7s", ca, log);
  const std::vector<Role> all = roles(uav_count, hosted);
  for (const Role& role : all) make_identity(root, role, valid_days, ca, log);
  fs::remove(log);
  umask(old_mask);
  std::printf("%s: %s (simulator, ground-station, %s, viewer, operator), valid %d days, for %s\n", root.c_str(),
              counted(static_cast<long long>(all.size()), "identity", "identities").c_str(),
              counted(static_cast<long long>(all.size()) - 4, "agent process", "agent processes").c_str(), valid_days,
              counted(uav_count, "UAV").c_str());
  std::printf("run it with: swarm run <scenario.yaml> --secure %s\n", dir.c_str());
  return 0;
}

}  // namespace

int pki_command(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::printf("usage: swarm pki init DIR [options]\n\n"
                "  init DIR   make the CAs, identities and signed documents of a secured domain\n"
                "             (swarm pki init --help for its options)\n");
    return 0;
  }
  if (args[0] != "init") throw UsageError("'" + args[0] + "' is not a pki command; allowed: init");
  return pki_init({args.begin() + 1, args.end()});
}

}  // namespace swarm::cli
