#!/usr/bin/env bash
# `swarm experiment run` stopped by a signal sent to it alone (kill, timeout,
# a batch scheduler; not Ctrl-C, which reaches the whole process group): its
# running training saves a checkpoint and stops with it, so nothing trains on
# orphaned, and the same command resumes the job from that checkpoint.
# Usage: experiment_interrupt_test.sh <swarm> <source-dir> <out-dir>
set -uo pipefail
swarm="$1" source="$2" out="$3/experiment_interrupt"
rm -rf "$out" && mkdir -p "$out" && cd "$out" || exit 1
ln -s "$source/scenarios" scenarios
fail() { echo "FAILED: $*"; exit 1; }
cat >long.yaml <<'EOF'
name: interrupt
description: one MAPPO training long enough to be stopped while it runs
trainings:
  - {id: mappo, algo: mappo, scenario: scenarios/tiny.yaml, features: aoi_ds, steps: 5000000,
     options: {checkpoint-every: 5000000}}
EOF
run_dir="$out/runs/experiments/interrupt/train/mappo/seed0"
# The training, found by its own output folder (unique to this test).
training() { pgrep -f -- "swarm train .*--out runs/experiments/interrupt/train/mappo/seed0" || true; }
cleanup() {
  [ -n "${runner:-}" ] && kill -KILL "$runner" 2>/dev/null
  for pid in $(training); do kill -KILL "$pid"; done
}
trap cleanup EXIT

"$swarm" experiment run long.yaml --jobs 1 --quiet >run1.txt 2>&1 &
runner=$!
for _ in $(seq 600); do  # until the training has written a few updates (≤ 60 s)
  [ "$(tail -n +2 "$run_dir/metrics.csv" 2>/dev/null | wc -l)" -ge 3 ] && break
  sleep 0.1
done
[ "$(tail -n +2 "$run_dir/metrics.csv" 2>/dev/null | wc -l)" -ge 3 ] || fail "the training never started: $(cat run1.txt)"
[ -n "$(training)" ] || fail "no training process found"
kill -TERM "$runner"
for _ in $(seq 300); do kill -0 "$runner" 2>/dev/null || break; sleep 0.1; done
kill -0 "$runner" 2>/dev/null && fail "swarm experiment run did not stop within 30 s of SIGTERM"
wait "$runner"; rc=$?
runner=
[ "$rc" = 130 ] || fail "an interrupted run should exit 130, not $rc: $(cat run1.txt)"
grep -q "interrupted; run the same command again to resume" run1.txt || fail "no resume hint: $(cat run1.txt)"
for _ in $(seq 100); do [ -z "$(training)" ] && break; sleep 0.1; done
[ -z "$(training)" ] || fail "the training runs on after its experiment was stopped (pid $(training))"
[ -f "$run_dir/checkpoint.pt" ] || fail "the stopped training saved no checkpoint: $(ls "$run_dir")"
[ ! -f "$run_dir/done.txt" ] || fail "a stopped training must not look done"
stopped_at=$(tail -n 1 "$run_dir/metrics.csv" | cut -d, -f2)

# The same command resumes the job from its checkpoint (stopped again at once).
"$swarm" experiment run long.yaml --jobs 1 --quiet >run2.txt 2>&1 &
runner=$!
for _ in $(seq 600); do
  [ "$(tail -n 1 "$run_dir/metrics.csv" | cut -d, -f2)" -gt "$stopped_at" ] && break
  sleep 0.1
done
kill -TERM "$runner"
wait "$runner"
runner=
grep -q " from_step=$stopped_at" "$run_dir/run.txt" ||
  fail "the second run did not resume from step $stopped_at: $(cat "$run_dir/run.txt")"
[ "$(tail -n 1 "$run_dir/metrics.csv" | cut -d, -f2)" -gt "$stopped_at" ] || fail "the resumed training made no progress"
echo "stopped by SIGTERM at step $stopped_at: checkpoint saved, no orphaned training; resumed from it"
