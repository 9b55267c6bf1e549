#!/usr/bin/env bash
# libFuzzer (Debian's clang 14) with ASan and UBSan on the project's parsers of
# untrusted input: the scenario loader, the ground station's journal, the
# policy-file loader an agent runs on a hot-swapped torch:PATH, the readers of
# blocked fields from files (zones.map, zones.terrain), and every
# received message type through the processes' protocol classes (fuzz/*.cpp).
# Each runs for SECONDS (default 600) from its committed seed corpus
# (fuzz/corpus/<name>/); what it adds goes to build-fuzz/corpus/<name>/, and a
# crash is written to build-fuzz/crash-<name>-* (make it a regression test,
# tagged [fuzz]; policy_file's are in tests/test_policy_file.cpp).
# Not part of CI.
# Usage: scripts/fuzz.sh [SECONDS] [name ...]      (names: scenario field journal policy_file messages)
#
# policy_file: the loader (policies/torch_policy.cpp, torch_archive.cpp,
# checkpoint.cpp, networks.cpp, network_input.cpp, qmix.cpp and what they call
# in agents/ and core/) is compiled here with clang++-14, ASan, UBSan and the
# fuzzer's coverage, and linked straight against Debian's libtorch 1.13, which
# is not instrumented (built with gcc; the same libstdc++, and
# -D_GLIBCXX_USE_CXX11_ABI=1 as it was built). ASan + libtorch works: our code
# is fully checked; every malloc and free, libtorch's too, goes through ASan's
# allocator (so leaks and huge allocations anywhere are reported), its libc
# calls (memcpy, ...) through ASan's interceptors, and a crash inside libtorch
# is still caught and reported. What ASan cannot see is an out-of-bounds
# access by libtorch's own code that lands in mapped memory, and libFuzzer has
# no coverage from inside libtorch (its zip reader, unpickler and TorchScript
# compiler): the harness's mutator keeps archives well formed to get past
# them. Leak detection stays on. Sources the load path does not reach (the
# simulator, the learners) are dropped with --gc-sections (lld), so they need
# not be compiled; objects are kept in build-fuzz/policy_file/. The harness
# also runs tests/data/policy_files/ (the regression inputs of
# tests/test_policy_file.cpp) every session.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(scenario field journal policy_file messages)
if ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-14 libfuzzer-14-dev
fi
out=build-fuzz
mkdir -p "$out"
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -I.)
build() {  # name sources... libraries
  local name=$1; shift
  [ "$out/fuzz_$name" -nt "fuzz/fuzz_$name.cpp" ] && [ -z "${FUZZ_REBUILD:-}" ] && return
  clang++-14 "${flags[@]}" "fuzz/fuzz_$name.cpp" "$@" -o "$out/fuzz_$name"
}
torch_flags=(-isystem /usr/include/torch/csrc/api/include -isystem /usr/include/eigen3 -D_GLIBCXX_USE_CXX11_ABI=1
             -DGLOG_CUSTOM_PREFIX_SUPPORT -DSWARM_SOURCE_DIR="\"$PWD\"" -ffunction-sections -fdata-sections)
torch_libs=(-fuse-ld=lld -Wl,--gc-sections -Wl,--no-as-needed -ltorch -ltorch_cpu -lc10 -Wl,--as-needed -lyaml-cpp -lz -lpthread)
stale() {  # object: missing, or older than its source or a project header it includes (its .d)
  [ -n "${FUZZ_REBUILD:-}" ] || [ ! -f "$1" ] || [ ! -f "${1%.o}.d" ] && return 0
  local dep
  for dep in $(sed -e 's/^[^:]*://' -e 's/\\$//' "${1%.o}.d"); do [ "$dep" -nt "$1" ] && return 0; done
  return 1
}
build_policy_file() {  # each source into build-fuzz/policy_file/ when stale, then the link
  local objects=() src obj
  mkdir -p "$out/policy_file"
  for src in fuzz/fuzz_policy_file.cpp policies/torch_policy.cpp policies/torch_archive.cpp policies/checkpoint.cpp \
             policies/networks.cpp policies/network_input.cpp policies/qmix.cpp agents/observation.cpp \
             agents/compact_input.cpp core/scenario.cpp core/field.cpp core/json.cpp core/digest.cpp core/stats.cpp; do
    obj="$out/policy_file/$(basename "$src" .cpp).o"
    objects+=("$obj")
    stale "$obj" || continue
    echo "fuzz.sh: compiling $src"
    # qmix.cpp: no ASan global-variable checks. Their registration table
    # holds every global of the file, the QMIX learner's vtable too, so
    # --gc-sections could not drop the learner (and the trainer it calls).
    local extra=()
    [ "$src" = policies/qmix.cpp ] && extra=(-mllvm -asan-globals=0)
    clang++-14 "${flags[@]/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,}" "${torch_flags[@]}" "${extra[@]}" -MMD \
      -c "$src" -o "$obj"
  done
  clang++-14 "${flags[@]}" "${objects[@]}" "${torch_libs[@]}" -o "$out/fuzz_policy_file"
}
# messages: the three protocol classes and what they call. entropy.cpp and
# prediction.cpp are compiled by g++ without instrumentation: clang rejects
# their target_clones functions with 8-lane vector arguments (an ABI error
# without AVX-512).
build_messages() {
  local src  # build() looks only at the harness's own file: any newer project source makes it stale
  for src in sim/* agents/* ground_station/* core/* view/* evidence/* protocol/*; do
    [ "$src" -nt "$out/fuzz_messages" ] && rm -f "$out/fuzz_messages" && break
  done
  local plain
  for plain in entropy prediction; do
    [ "$out/$plain.o" -nt "evidence/$plain.cpp" ] || g++ -std=c++17 -O2 -g -Wno-psabi -I. -I/usr/include/eigen3 \
      -c "evidence/$plain.cpp" -o "$out/$plain.o"
  done
  build messages -I/usr/include/eigen3 -DSWARM_SOURCE_DIR="\"$PWD\"" \
    sim/sim_protocol.cpp sim/simulator.cpp sim/sensor.cpp sim/world.cpp sim/view_tracker.cpp sim/channel.cpp \
    sim/target_motion.cpp evidence/reliability.cpp \
    agents/agent.cpp agents/agent_protocol.cpp agents/compact_input.cpp agents/evidence_buffer.cpp agents/observation.cpp \
    evidence/belief_map.cpp evidence/propagation.cpp ground_station/ground_station.cpp "$out/entropy.o" \
    "$out/prediction.o" ground_station/journal.cpp \
    ground_station/station_protocol.cpp core/scenario.cpp core/field.cpp core/json.cpp core/digest.cpp core/stats.cpp \
    view/frame.cpp view/feed.cpp -lyaml-cpp
}
for name in "${names[@]}"; do
  case $name in
    scenario) build scenario core/scenario.cpp core/field.cpp core/json.cpp core/digest.cpp core/stats.cpp -lyaml-cpp ;;
    field) build field core/field.cpp core/scenario.cpp core/json.cpp core/digest.cpp core/stats.cpp -lyaml-cpp ;;
    journal) build journal -I/usr/include/eigen3 ground_station/journal.cpp ;;
    policy_file) build_policy_file ;;
    messages) build_messages ;;
    *) echo "fuzz.sh: unknown harness '$name'; allowed: scenario field journal policy_file messages" >&2; exit 2 ;;
  esac
  mkdir -p "$out/corpus/$name"
  max_len=65536 more=()
  # policy files: the seed checkpoint is 123 KB; the regression inputs too
  [ "$name" = policy_file ] && max_len=262144 more=(../tests/data/policy_files)
  echo "== $name: $seconds s ($(date -u '+%F %H:%M UTC'))"
  (cd "$out" && ./"fuzz_$name" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
     -artifact_prefix="crash-$name-" -print_final_stats=1 "corpus/$name" "../fuzz/corpus/$name" "${more[@]}") 2>&1 |
    grep -E "^#[0-9]+.*(DONE|INITED)|stat::|ERROR|SUMMARY|crash-" || true
  ls "$out"/crash-"$name"-* 2>/dev/null && { echo "fuzz.sh: $name crashed (see above)"; exit 1; }
done
echo "fuzz.sh: no crash"
