#!/usr/bin/env bash
# Multi-host: the ground station and simulator on one network namespace, the
# agents on two others, joined by veth pairs to a bridge in a fourth. DDS
# discovers and talks over those interfaces only (no loopback), and the run
# must print the digest of the in-process environment and of a loopback run.
# Needs root (CI runs as root). Usage: multihost_test.sh <swarm> <scenario> <domain>
set -euo pipefail
swarm="$1" scenario="$2" domain="$3"
tag="sw$$"
bridge_ns="${tag}b"
hosts=("${tag}h0" "${tag}h1" "${tag}h2")

cleanup() {
  for ns in "${hosts[@]}" "$bridge_ns"; do ip netns del "$ns" 2>/dev/null || true; done
}
trap cleanup EXIT

ip netns add "$bridge_ns"
ip -n "$bridge_ns" link add br0 type bridge
ip -n "$bridge_ns" link set br0 up
for i in 0 1 2; do
  ns="${hosts[$i]}"
  ip netns add "$ns"
  ip link add eth0 netns "$ns" type veth peer name "p$i" netns "$bridge_ns"
  ip -n "$ns" addr add "10.77.0.$((i + 1))/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
  ip -n "$bridge_ns" link set "p$i" master br0
  ip -n "$bridge_ns" link set "p$i" up
done
# The hosts reach one another only through the bridge; each has just lo and eth0.
[[ $(ip -n "${hosts[1]}" -o link show | wc -l) -eq 2 ]]

peers='<Peer address="10.77.0.1"/><Peer address="10.77.0.2"/><Peer address="10.77.0.3"/>'
export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"eth0\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><LeaseDuration>2s</LeaseDuration><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers>$peers</Peers></Discovery></Domain></CycloneDDS>"

args=("$scenario" --policy greedy --seed 5 --episodes 2 --quiet)
expected=$("$swarm" episode "${args[@]}" | grep '^digest')
across=$(ip netns exec "${hosts[0]}" "$swarm" run "${args[@]}" --domain "$domain" \
           --agent-netns "${hosts[1]},${hosts[2]}" | grep '^digest')
loopback=$(env -u CYCLONEDDS_URI "$swarm" run "${args[@]}" --domain "$domain" | grep '^digest')
echo "in process: $expected"
echo "3 hosts:    $across"
echo "loopback:   $loopback"
[[ "$across" == "$expected" && "$loopback" == "$expected" ]]
