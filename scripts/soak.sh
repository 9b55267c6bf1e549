#!/usr/bin/env bash
# Load and soak (issue 11, item 5): 1,000 lockstep episodes over DDS, then
# ~10 minutes of real time with random agent and ground-station kills under
# --respawn. Checks, and prints for BENCHMARKS.md:
#   - no acknowledged record lost or fused twice: records fused = the sum of
#     the highest acknowledged sequence numbers (every fused record advanced
#     its UAV's sequence number); in lockstep also 0 duplicate deliveries and
#     the digest of `swarm episode` on the same seeds;
#   - resident memory (VmRSS) of every process within 5% of where it was
#     after its first minute: every process sampled for 2 minutes or more (a
#     process restarted under --respawn is a new one, with a count of its
#     own). RSS moves by ±10% from one second to the next in real time (each
#     tick's messages), so a figure is the median of samples taken every 5 s:
#     over the process's second minute, against over its last minute. The
#     processes that lived through a phase get a minute-by-minute series too.
# Then a lossy phase (issue 26): the channel on (burst loss, Rayleigh range,
# latency with jitter, an uplink budget, a bounded buffer that refuses the
# newest), in lockstep (the digest of `swarm episode`, no resend, no
# duplicate) and in real time; in every episode every record the ground
# station acknowledged was fused exactly once or dropped by the full buffer,
# nothing else: acknowledged = fused + given up on board (Uplink.given_up).
# Usage: scripts/soak.sh [build-dir] [realtime-seconds] [lockstep-episodes] [lossy-episodes]   (~25 minutes with the defaults)
#   lockstep-episodes 0 runs the real-time phase alone; SOAK_DOMAIN picks the
#   DDS domain (97), so that two soaks can run side by side; SOAK_KEEP=1 keeps
#   the samples and logs.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build} seconds=${2:-600} lockstep_episodes=${3:-1000} lossy_episodes=${4:-300}
swarm=$build/bin/swarm
scenario=scenarios/default.yaml
domain=${SOAK_DOMAIN:-97}
out=$(mktemp -d)
[ -z "${SOAK_KEEP:-}" ] || echo "soak: keeping $out"
trap 'kill $run 2>/dev/null || true; [ -n "${SOAK_KEEP:-}" ] || rm -rf "$out"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
source tests/ground_counts.sh

# VmRSS in kB of every process of the run on $domain, "pid label kB" a line.
rss() {
  for pid in $(pgrep -f -- "--domain $domain( |$)"); do
    local label
    label=$(tr '\0' ' ' 2>/dev/null </proc/$pid/cmdline | awk '{n=split($1,p,"/"); printf "%s %s %s", p[n], $2, $3}') || continue
    local kb
    kb=$(awk '/^VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null) || continue
    [ -n "$kb" ] && echo "$pid $label $kb"
  done | sort
}

# The median of the third field for each pair of the first two, from
# "pid group kB rest…" lines (group a number), as "pid group kB rest…": the
# pairs in order of pid and group.
group_medians() {
  sort -k1,1n -k2,2n -k3,3n |
    awk '{key = $1 " " $2; if (!(key in n)) order[++keys] = key; n[key]++; v[key, n[key]] = $3
          $1 = $2 = $3 = ""; rest[key] = $0}
         END {for (i = 1; i <= keys; i++) print order[i], v[order[i], int((n[order[i]] + 1) / 2)] rest[order[i]]}'
}

# The median VmRSS of each process in each minute, in MB, a line a process:
# from file $1 ("t pid w1 w2 w3 kB" lines, t: seconds into the phase), for
# the processes in file $2 (pids in its first column).
minute_series() {
  awk 'NR == FNR {keep[$1] = 1; next}
       ($2 in keep) {printf "%s %d %s %s %s %s\n", $2, int(($1 - 1) / 60) + 1, $6, $3, $4, $5}' "$2" "$1" |
    group_medians |
    awk '{if (!($1 in line)) label[$1] = $4 " " $5 " " $6; line[$1] = line[$1] sprintf(" %.2f", $3 / 1000)}
         END {for (p in line) printf "  %-28s%s\n", label[p], line[p]}' | sort
}

# Each process's resident size early and late in its own life, from the
# samples in $1 up to second $2 of the phase: for every process sampled over
# 2 minutes or more, the median over its second minute and over its last
# (which overlap when it lived under 3), as "pid kB kB from to w1 w2 w3"
# (from, to: the seconds of its first and last sample). A process restarted
# under --respawn is a new process, with a count of its own.
lifetime_medians() {
  awk -v end="$2" '$1 <= end {if (!($2 in from)) from[$2] = $1; to[$2] = $1; line[NR] = $0}
    END {for (i in line) {split(line[i], f, " "); p = f[2]; age = f[1] - from[p]
           if (to[p] - from[p] < 120) continue
           if (age > 60 && age <= 120) print p, 1, f[6], from[p], to[p], f[3], f[4], f[5]
           if (f[1] > to[p] - 60) print p, 2, f[6], from[p], to[p], f[3], f[4], f[5]}}' "$1" |
    group_medians |
    awk '$2 == 1 {early[$1] = $3; next} {$2 = early[$1]; print}'  # the second minute, then the last
}

# Prints the phase's memory figures from its samples $1 and fails if a process
# moved by more than 5%: the minute-by-minute series of the processes that
# lived through the phase, then every process's own comparison.
report_memory() {
  local end
  # The time of the last sample with every process in it; later ones were
  # taken while the run shut down.
  end=$(awk '{count[$1]++} END {for (n in count) if (count[n] > most) most = count[n]
                                for (n in count) if (count[n] == most && n + 0 > last) last = n + 0; print last}' "$1")
  lifetime_medians "$1" "$end" >"$1.medians"
  echo "resident size by minute (median of its 5-s samples, MB), every process that lived through the phase:"
  minute_series "$1" <(awk -v end="$end" '$4 <= 10 && $5 == end' "$1.medians")
  echo "resident size late against early in each process's life (every process sampled for 2 minutes or more):"
  awk '{d = ($3 - $2) / $2 * 100
        printf "  %-28s %7d kB (median, its 2nd minute), %7d kB (median, its last) (%+.1f%%), sampled %d-%d s\n", $6" "$7" "$8, $2, $3, d, $4, $5
        if (d > 5 || d < -5) bad = 1} END {exit bad}' "$1.medians"
}

# Samples rss() every 5 s while $1 runs into $2 ("t pid w1 w2 w3 kB" lines,
# t: seconds into the phase).
sample_rss() {
  local pid=$1 all=$2 start=$SECONDS
  : >"$all"
  while kill -0 "$pid" 2>/dev/null; do
    sleep 5
    rss | sed "s/^/$((SECONDS - start)) /" >>"$all" || true
  done
}

counts() {  # the ground station's counts line, checked: fused = acknowledged
  local line
  line=$(grep '^ground station:' "$1") || fail "no ground-station counts in $1"
  ground_counts "$line" || fail "cannot read: $line"
  [ "$FUSED" = "$ACKED" ] || fail "fused $FUSED records but acknowledged $ACKED"
  echo "$DUPLICATES $FUSED"
}

lockstep_phase() {
  echo "== $lockstep_episodes lockstep episodes over DDS ($(date -u '+%F %H:%M UTC'), $(nproc) cores)"
  expected=$("$swarm" episode "$scenario" --episodes $lockstep_episodes | grep '^digest')
  start=$(date +%s)
  "$swarm" run "$scenario" --episodes $lockstep_episodes --domain $domain --quiet --respawn >"$out/lockstep.txt" 2>"$out/lockstep.err" &
  run=$!
  sample_rss $run "$out/rss_all"
  wait $run || fail "the lockstep run failed: $(cat "$out/lockstep.err")"
  read -r duplicates fused < <(counts "$out/lockstep.txt")
  [ "$duplicates" = 0 ] || fail "lockstep: $duplicates duplicate deliveries"
  [ "$(grep '^digest' "$out/lockstep.txt")" = "$expected" ] || fail "lockstep digest differs from swarm episode's"
  echo "$(( $(date +%s) - start )) s; $(grep -o '[0-9]* ticks in [0-9.]* s of stepping = [0-9]* ticks/s' "$out/lockstep.txt")"
  echo "$fused records fused = acknowledged, 0 duplicates; $expected (= swarm episode)"
  report_memory "$out/rss_all" || fail "lockstep: resident memory moved by more than 5%"
}
[ "$lockstep_episodes" = 0 ] || lockstep_phase

echo "== real time, $seconds s, random kills under --respawn ($(date -u '+%F %H:%M UTC'), $(nproc) cores)"
episodes=$(( seconds * 50 / 160 ))  # ~160 ticks an episode at 50 Hz
"$swarm" run "$scenario" --mode realtime --episodes $episodes --domain $domain --quiet --respawn \
  >"$out/realtime.txt" 2>"$out/realtime.err" &
run=$!
sample_rss $run "$out/rt_all" &
sampler=$!
RANDOM=11
started=$(date +%s) kills_gs=0 kills_agent=0
while kill -0 $run 2>/dev/null; do
  sleep $(( 15 + RANDOM % 20 ))
  now=$(( $(date +%s) - started ))
  [ $now -ge $(( seconds - 30 )) ] && continue  # the last half-minute without kills
  if (( RANDOM % 3 == 0 )); then
    pid=$(pgrep -f "swarm-gs .*--domain $domain( |$)" | head -1) && kill -KILL "$pid" 2>/dev/null && kills_gs=$((kills_gs + 1))
  else
    uav=$(( RANDOM % 3 ))
    pid=$(pgrep -f "swarm-agent --uav $uav .*--domain $domain( |$)" | head -1) && kill -KILL "$pid" 2>/dev/null &&
      kills_agent=$((kills_agent + 1))
  fi
done
wait $sampler || true
wait $run || fail "the real-time run failed: $(cat "$out/realtime.err")"
read -r duplicates fused < <(counts "$out/realtime.txt")
echo "$(( $(date +%s) - started )) s, $episodes episodes; killed the ground station $kills_gs times and an agent $kills_agent times"
echo "restarts reported: $(grep -c 'restarted (--respawn)' "$out/realtime.txt" || true)"
echo "$fused records fused = acknowledged; $duplicates deliveries ignored as duplicates (real-time resends of unacknowledged records)"
grep '^real time' "$out/realtime.txt"
report_memory "$out/rt_all" || fail "real time: resident memory moved by more than 5%"

# Every episode of a --json file: acked = fused + given up on board, exactly
# (the ground station acknowledges only what it fused or was told was given
# up; docs/dds.md, "Exactly once"), given up <= dropped; in lockstep no
# duplicate and nothing resent.
exactly_once_or_dropped() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
lines = [json.loads(line) for line in open(sys.argv[1])]
lockstep = sys.argv[2] == "lockstep"
for e in lines:
    fused, acked, dropped, given_up = e["fused"], e["acked"], e["records_dropped"], e["given_up"]
    if acked != fused + given_up or given_up > dropped:
        sys.exit(f"seed {e['seed']}: fused {fused} + given up {given_up} against acknowledged {acked} "
                 f"({dropped} dropped on board): a record was lost")
    if lockstep and (e["duplicates"] or e["records_resent"]):
        sys.exit(f"seed {e['seed']}: lockstep sent {e['records_resent']} records again, {e['duplicates']} duplicates")
print(f"{len(lines)} episodes: {sum(e['fused'] for e in lines)} records fused, "
      f"{sum(e['records_dropped'] for e in lines)} dropped by a full buffer, "
      f"{sum(e['records_delayed'] for e in lines)} delayed, {sum(e['outage_steps'] for e in lines)} outage UAV-steps, "
      f"{sum(e['records_resent'] for e in lines)} resent; none lost, none fused twice")
PY
}

lossy=(--set link.burst.enter=0.05 --set link.burst.leave=0.25 --set link.burst.loss_good=0.02
       --set link.range.model=rayleigh --set link.range.radius=40 --set link.latency.steps=2
       --set link.latency.jitter=2 --set link.uplink_budget=30 --set comms.buffer_limit=200
       --set comms.buffer_drop=newest)
if [ "$lossy_episodes" != 0 ]; then
  echo "== lossy channel: $lossy_episodes lockstep episodes on urban, then $((seconds / 5)) s of real time ($(date -u '+%F %H:%M UTC'))"
  expected=$("$swarm" episode scenarios/urban.yaml --episodes $lossy_episodes "${lossy[@]}" | grep '^digest')
  "$swarm" run scenarios/urban.yaml --episodes $lossy_episodes --domain $domain --quiet "${lossy[@]}" \
    --json "$out/lossy.jsonl" >"$out/lossy.txt" 2>"$out/lossy.err" || fail "the lossy run failed: $(cat "$out/lossy.err")"
  [ "$(grep '^digest' "$out/lossy.txt")" = "$expected" ] || fail "lossy lockstep digest differs from swarm episode's"
  exactly_once_or_dropped "$out/lossy.jsonl" lockstep || fail "lossy lockstep bookkeeping"
  grep '^channel' "$out/lossy.txt"
  echo "$expected (= swarm episode)"
  "$swarm" run scenarios/urban.yaml --mode realtime --episodes $(( seconds / 5 * 50 / 200 + 1 )) --domain $domain --quiet \
    "${lossy[@]}" --json "$out/lossy_rt.jsonl" >"$out/lossy_rt.txt" 2>"$out/lossy_rt.err" ||
    fail "the lossy real-time run failed: $(cat "$out/lossy_rt.err")"
  exactly_once_or_dropped "$out/lossy_rt.jsonl" realtime || fail "lossy real-time bookkeeping"
  grep '^channel\|^real time' "$out/lossy_rt.txt"
fi
echo "soak passed"
