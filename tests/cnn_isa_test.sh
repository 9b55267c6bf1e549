#!/usr/bin/env bash
# A CNN encoder trains to the same bits whatever the x86 CPU: swarm caps
# oneDNN, which runs libtorch's convolutions, at AVX2 (configure_cpu, policies/networks.hpp).
# A run with DNNL_MAX_CPU_ISA unset must equal one
# with it set to AVX2; on a CPU with AVX-512, a run that asks for AVX-512
# kernels must differ from both (the user's setting is kept, and the
# comparison above is not vacuous).
# Usage: cnn_isa_test.sh <swarm> <source-dir> <out-dir>
set -uo pipefail
swarm="$1" source="$2" out="$3/cnn_isa"
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*"; exit 1; }
train() {  # train <dir> [env assignment]
  local dir="$1"; shift
  env "$@" "$swarm" train --algo mappo --scenario "$source/scenarios/tiny.yaml" --envs 4 --rollout 16 \
    --encoder window --features vanilla --steps 256 --quiet --out "$out/$dir" >/dev/null || fail "training $dir"
  # every column but wall_seconds and steps_per_second (4, 5)
  cut -d, -f1-3,6- "$out/$dir/metrics.csv"
}
pinned=$(train pinned -u DNNL_MAX_CPU_ISA)
avx2=$(train avx2 DNNL_MAX_CPU_ISA=AVX2)
[[ "$pinned" == "$avx2" ]] || fail "unset and AVX2 differ:"$'\n'"$pinned"$'\n'"$avx2"
if grep -qw avx512f /proc/cpuinfo; then
  avx512=$(train avx512 DNNL_MAX_CPU_ISA=AVX512_CORE)
  [[ "$avx512" != "$pinned" ]] || fail "AVX-512 kernels gave the AVX2 bits: the comparison proves nothing here"
  echo "AVX-512 CPU: the pinned run equals AVX2's and differs from AVX-512's"
else
  echo "no AVX-512 on this CPU: the pinned run equals AVX2's"
fi
