#!/bin/bash
# The simulator does not spin while it waits (issue 11, item 7): in real time
# with agents slow enough that uplinks come late, a late uplink waits in its
# reader while the actions are collected. With one waitset on every reader
# that sample kept the wait returning at once (~2,800 returns a tick were
# measured); with a waitset a phase the simulator wakes a few times a tick.
# The bound, 50 a tick, is a count, not a time.
#
#   no_spin_test.sh <swarm> <source-dir> <domain>
set -euo pipefail
swarm=$1 source=$2 domain=$3
fail() { echo "FAILED: $*" >&2; exit 1; }
line=$("$swarm" run "$source/scenarios/default.yaml" --mode realtime --episodes 1 --domain "$domain" --quiet \
  --decision-delay-ms 30 --json - 2>/dev/null)
length=$(grep -o '"length":[0-9]*' <<<"$line" | cut -d: -f2)
wakeups=$(grep -o '"sim_wakeups":[0-9]*' <<<"$line" | cut -d: -f2)
late=$(grep -o '"late_uplinks":[0-9]*' <<<"$line" | cut -d: -f2)
[ -n "$length" ] && [ -n "$wakeups" ] || fail "no length or sim_wakeups in: $line"
[ "$late" -gt 0 ] || fail "no uplink came late: the case is not exercised ($line)"
[ "$wakeups" -le $(( 50 * length )) ] || fail "the simulator woke $wakeups times in $length ticks (a spin)"
echo "$wakeups wakeups in $length ticks ($late uplinks late): $(( wakeups / length )) a tick"
