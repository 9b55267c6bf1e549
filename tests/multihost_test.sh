#!/usr/bin/env bash
# Multi-host: the ground station and simulator on one network namespace, the
# agents on two others, joined by veth pairs to a bridge in a fourth. DDS
# discovers and talks over those interfaces only (no loopback), and the run
# must print the digest of the in-process environment and of a loopback run,
# started the way docs/dds.md's "Several hosts" says (--interface, --peers,
# --agent-hosts, --agent-launch).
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

# The documented recipe (docs/dds.md, "Several hosts"): every process on eth0 with
# the hosts' addresses as peers; the agents started on the other hosts through a
# launch template (here `ip netns exec`, as `ssh {host}` or `srun -w {host}` would).
run_across() {
  ip netns exec "${hosts[0]}" "$swarm" run "$@" --domain "$domain" --interface eth0 \
    --peers 10.77.0.1,10.77.0.2,10.77.0.3 --agent-hosts "${hosts[1]},${hosts[2]}" \
    --agent-launch 'ip netns exec {host}'
}

args=("$scenario" --policy greedy --seed 5 --episodes 2 --quiet)
expected=$("$swarm" episode "${args[@]}" | grep '^digest')
across=$(run_across "${args[@]}" | grep '^digest')
loopback=$("$swarm" run "${args[@]}" --domain "$domain" | grep '^digest')
echo "in process: $expected"
echo "3 hosts:    $across"
echo "loopback:   $loopback"
[[ "$across" == "$expected" && "$loopback" == "$expected" ]]

# Delay and loss on the links (tc netem), where this kernel has netem: the
# lockstep digest is unchanged (reliable DDS resends what was lost), and real
# time says what it lost to the delay.
if ip netns exec "${hosts[1]}" tc qdisc add dev eth0 root netem delay 15ms loss 2% 2>/dev/null; then
  ip netns exec "${hosts[2]}" tc qdisc add dev eth0 root netem delay 15ms loss 2%
  impaired=$(run_across "${args[@]}" | grep '^digest')
  echo "3 hosts, 15 ms and 2% loss on the agents' links: $impaired"
  [[ "$impaired" == "$expected" ]]
  realtime=$(run_across "$scenario" --policy greedy --seed 5 --episodes 1 --quiet --mode realtime)
  echo "$realtime" | grep -E '^real time'
  # An uplink 15 ms late misses the half tick (10 ms at 50 Hz) it is waited for.
  echo "$realtime" | awk '/^real time at/ { lost = $6 + $(NF - 5) } END { exit !(lost > 0) }' || {
    echo "FAILED: 15 ms more on every uplink at 50 Hz should make uplinks late"; exit 1; }
else
  echo "NOTE: this kernel has no netem qdisc (tc qdisc add ... netem: unknown), so the delay and loss part was not run"
fi
