// `swarm policy`: tells a running agent to load another policy at its next
// tick boundary, and reports the agent's acknowledgement.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/scenario.hpp"
#include "idl/process.hpp"
#include "idl/security.hpp"
#include "policies/policy.hpp"

namespace swarm::cli {

int policy_command(const std::vector<std::string>& args) {
  std::string uav_text, policy, domain_text = "0", timeout_text = "10000", secure;
  ArgParser parser("swarm policy --uav K --policy NAME [options]",
                   "Hot-swaps the policy of UAV K in a running `swarm run`: the agent loads it at its next tick\n"
                   "boundary and acknowledges; a policy that cannot be loaded leaves the old one in place.");
  parser.option("--uav", "K", "the UAV whose policy to change", &uav_text);
  parser.option("--policy", "SPEC",
                std::string("the policy to load: ") + policies::kPolicyNames +
                    "; a relative PATH is taken from where swarm policy runs",
                &policy);
  parser.option("--domain", "D", "DDS domain id of the run (default 0)", &domain_text);
  parser.option("--timeout-ms", "T", "how long to wait for the acknowledgement (default 10000)", &timeout_text);
  parser.option("--secure", "DIR", "a secured run (swarm run --secure DIR): join as DIR's operator identity", &secure);
  if (!parser.parse(args)) return 0;
  if (uav_text.empty() || policy.empty()) throw UsageError("--uav and --policy are required (see --help)");
  const int uav = static_cast<int>(to_unsigned("--uav", uav_text, 0, 100000));
  // Checked here, before anything is sent: the agent runs elsewhere.
  const std::string spec = policies::resolve_policy_spec(policy);
  const int domain = static_cast<int>(to_unsigned("--domain", domain_text, 0, 232));
  const std::chrono::milliseconds timeout(to_unsigned("--timeout-ms", timeout_text, 1, 3600000));
  dds::ensure_local_config();
  if (!secure.empty()) dds::use_identity(secure, "operator");

  dds::Node node(domain);
  auto writer = node.writer(node.topics().policy_command, "", dds::durable_qos());
  auto acks = node.reader(node.topics().policy_ack, "", dds::durable_qos());
  auto scenarios = node.reader(node.topics().scenario, "", dds::durable_qos());
  dds::WaitSet waitset(node.participant());
  waitset.attach(acks);
  waitset.attach(scenarios);
  int uav_count = -1;
  const auto read_scenario = [&] {
    scenarios.take_each([&](const swarm_ScenarioMsg& m) {
      uav_count = core::parse_scenario(m.yaml, "the run's scenario").uav_count;
    });
  };
  dds::wait_for(waitset, read_scenario, [&] { return uav_count >= 0 && writer.matched() >= 1 && acks.matched() >= 1; },
                timeout, "a run with agents on domain " + std::to_string(domain));
  if (uav >= uav_count)
    throw UsageError("--uav " + std::to_string(uav) + ": the run on domain " + std::to_string(domain) + " has " +
                     std::to_string(uav_count) + (uav_count == 1 ? " UAV (0)" : " UAVs (0.." + std::to_string(uav_count - 1) + ")"));
  const int id = static_cast<int>(getpid());
  swarm_PolicyCommand command{uav, id, const_cast<char*>(spec.c_str())};
  writer.write(command);
  bool answered = false, ok = false;
  dds::wait_for(
      waitset,
      [&] {
        acks.take_each([&](const swarm_PolicyAck& a) {
          if (a.uav != uav || a.id != id) return;
          answered = true;
          ok = a.ok;
          std::printf("UAV %d: %s (%s)\n", uav, a.message, a.ok ? "swapped" : "refused");
        });
      },
      [&] { return answered; }, timeout, "UAV " + std::to_string(uav) + " to acknowledge");
  return ok ? 0 : 1;
}

}  // namespace swarm::cli
