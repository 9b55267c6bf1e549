#!/usr/bin/env bash
# The soak (issue 40, item 5): today's protocol (per-process bundles, the map
# partition, wire loss) for an hour, three runs side by side, each with
# --respawn and a JSON line an episode:
#   A  lockstep K = 3   (default.yaml), 5% of every datagram lost on the wire
#      (--wire-loss 50); an agent SIGKILLed every 1-3 minutes;
#   B  lockstep K = 16  (large.yaml, 8 UAVs a process); the ground station
#      SIGKILLed every 1-3 minutes (it recovers from its journal);
#   C  real time K = 64 (large.yaml with 64 UAVs, 32 a process, 10 Hz), never
#      killed: every process of it lives the whole hour;
# and every 5 minutes (a quarter of a shorter soak) a short run on a fourth domain whose simulator or whose
# launcher (`swarm run` itself) is SIGKILLed: the run must say so and exit
# non-zero, or the killed launcher's children must end by themselves, within
# 10 s, with no process of that domain left.
# At the end A, B and C are stopped (SIGTERM) and checked, every finished
# episode: nothing lost or fused twice (records fused + given up on board =
# the acknowledged sum); A's and B's digests those of `swarm episode` on the
# same seeds. Every process is sampled every 10 s (VmRSS, user + system CPU);
# for each that lived 20 minutes or more: the median resident size over its
# minutes 1-10 against over its last 10, and its CPU a tick (lockstep: CPU
# seconds over the ticks its run stepped meanwhile; real time, at a fixed
# rate, CPU seconds a second) over the same windows; each must be within 5%.
# The lockstep runs are niced (5) so that the real-time one keeps its clock.
# Usage: scripts/soak.sh [build-dir] [minutes]   (60 by default; SOAK_DOMAIN
#   picks the first of four DDS domains, 97 by default; SOAK_KEEP=1 keeps the
#   samples and logs; the analysis alone: scripts/soak.sh --analyse DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
analyse_only=
if [ "${1:-}" = --analyse ]; then analyse_only=$2; fi
build=${1:-build} minutes=${2:-60}
swarm=$build/bin/swarm
base=${SOAK_DOMAIN:-97}
dom_a=$base dom_b=$((base + 1)) dom_c=$((base + 2)) dom_d=$((base + 3))

analyse() {  # the checks and the figures, from the samples and JSON lines in $1
  /usr/bin/python3 scripts/soak_report.py "$1"
}
if [ -n "$analyse_only" ]; then analyse "$analyse_only"; exit; fi

out=$(mktemp -d)
echo "soak: $minutes minutes from $(date -u '+%F %H:%M UTC') on $(nproc) cores; samples and logs in $out"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 1
  for d in $dom_a $dom_b $dom_c $dom_d; do pkill -KILL -f -- "--domain $d( |$)" 2>/dev/null || true; done
  [ -n "${SOAK_KEEP:-}" ] || rm -rf "$out"
}
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

start_run() {  # name domain niceness, then swarm run's arguments
  local name=$1 domain=$2 niceness=$3; shift 3
  nice -n "$niceness" "$swarm" run "$@" --episodes 100000 --domain "$domain" --quiet --respawn \
    --json "$out/$name.jsonl" >"$out/$name.out" 2>"$out/$name.err" &
  pids+=($!)
  echo "$name $! $domain $*" >>"$out/runs"
}
: >"$out/runs"
start_run A $dom_a 5 scenarios/default.yaml --wire-loss 50
start_run B $dom_b 5 scenarios/large.yaml --uavs-per-agent 8
start_run C $dom_c 0 scenarios/large.yaml --set uavs.count=64 --uavs-per-agent 32 --mode realtime --set dds.tick_hz=10

# Every 10 s: "t pid domain rss_kB cpu_ticks label" for every process of the
# four domains, and "t run lines ticks" for each run (its JSON so far).
sample() {
  local t=$1 d pid
  for d in $dom_a $dom_b $dom_c $dom_d; do
    for pid in $(pgrep -f -- "--domain $d( |$)"); do
      local label rss cpu
      label=$(tr '\0' ' ' 2>/dev/null </proc/$pid/cmdline | awk '{n = split($1, p, "/"); l = p[n]; for (i = 2; i < NF; i++) if ($i == "--uav") l = l "-" $(i + 1); print l}') || continue
      rss=$(awk '/^VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null) || continue
      cpu=$(awk '{sub(/^.*\) /, ""); print $12 + $13}' /proc/$pid/stat 2>/dev/null) || continue
      [ -n "$rss" ] && [ -n "$label" ] && echo "$t $pid $d $rss $cpu $label" >>"$out/samples"
    done
  done
  for name in A B C; do
    awk -v t="$t" -v name=$name '{n++; if (match($0, /"length":[0-9]+/)) ticks += substr($0, RSTART + 9, RLENGTH - 9)}
      END {print t, name, n + 0, ticks + 0}' "$out/$name.jsonl" 2>/dev/null >>"$out/progress" || true
  done
}

kill_one() {  # domain pattern: SIGKILL one matching process, echo its label
  local pid
  pid=$(pgrep -f -- "$2.*--domain $1( |$)" | shuf -n 1) || return 0
  [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null && echo "$(date +%s) $1 $2 $pid" >>"$out/kills"
}

# A short run on domain D whose simulator (or launcher) is SIGKILLed after 5 s.
short_fault() {
  local what=$1 log="$out/fault_$(date +%s)_$1"
  "$swarm" run scenarios/default.yaml --episodes 100000 --domain $dom_d --quiet >"$log.out" 2>"$log.err" &
  local run=$!
  sleep 5
  if [ "$what" = simulator ]; then
    pkill -KILL -f -- "swarm-sim .*--domain $dom_d( |$)" || fail "no simulator on domain $dom_d"
    local ok=
    for _ in $(seq 100); do kill -0 $run 2>/dev/null || { ok=1; break; }; sleep 0.1; done
    [ -n "$ok" ] || fail "swarm run still running 10 s after its simulator was killed"
    wait $run && fail "swarm run exited 0 after its simulator was killed"
    grep -q "swarm-sim" "$log.err" || fail "swarm run does not name the simulator: $(cat "$log.err")"
  else
    kill -KILL $run
    wait $run 2>/dev/null || true
  fi
  for _ in $(seq 100); do pgrep -f -- "--domain $dom_d( |$)" >/dev/null || break; sleep 0.1; done
  ! pgrep -af -- "--domain $dom_d( |$)" || fail "processes left 10 s after the $what was killed"
  echo "$(date +%s) $what" >>"$out/faults"
}

RANDOM=40
started=$SECONDS end=$((SECONDS + minutes * 60))
next_a=$((started + 60 + RANDOM % 120)) next_b=$((started + 60 + RANDOM % 120)) fault_every=$(( minutes * 60 / 4 < 300 ? minutes * 60 / 4 : 300 ))
next_fault=$((started + fault_every))
faults=(simulator launcher)
fault_count=0
while [ $SECONDS -lt $end ]; do
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || fail "a run ended early: $(grep -l . "$out"/*.err | xargs tail -n 3)"; done
  sample $((SECONDS - started))
  now=$SECONDS
  if [ $now -ge $next_a ] && [ $now -lt $((end - 120)) ]; then
    kill_one $dom_a "swarm-agent"; next_a=$((now + 60 + RANDOM % 120))
  fi
  if [ $now -ge $next_b ] && [ $now -lt $((end - 120)) ]; then
    kill_one $dom_b "swarm-gs"; next_b=$((now + 60 + RANDOM % 120))
  fi
  if [ $now -ge $next_fault ] && [ $now -lt $((end - 60)) ]; then
    short_fault "${faults[$((fault_count % 2))]}"; fault_count=$((fault_count + 1)); next_fault=$((now + fault_every))
  fi
  sleep 10
done
sample $((SECONDS - started))
for p in "${pids[@]}"; do kill -TERM "$p"; done
for p in "${pids[@]}"; do wait "$p" || true; done
pids=()

# swarm episode on the seeds each lockstep run finished: the digests to match.
while read -r name pid domain args; do
  [ "$name" = C ] && continue
  n=$(wc -l <"$out/$name.jsonl")
  read -r -a argv <<<"$args"
  # The in-process run takes the scenario and --set overrides, not the DDS options.
  scenario_args=()
  i=0
  while [ $i -lt ${#argv[@]} ]; do
    case "${argv[$i]}" in
      --set) scenario_args+=(--set "${argv[$((i + 1))]}"); i=$((i + 2)) ;;
      --uavs-per-agent|--wire-loss|--mode) i=$((i + 2)) ;;
      *) scenario_args+=("${argv[$i]}"); i=$((i + 1)) ;;
    esac
  done
  "$swarm" episode "${scenario_args[@]}" --episodes "$n" --json "$out/$name.expected.jsonl" >/dev/null
done <"$out/runs"
analyse "$out"
