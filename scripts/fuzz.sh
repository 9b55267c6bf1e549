#!/usr/bin/env bash
# libFuzzer (Debian's clang 14) with ASan and UBSan on the project's parsers of
# untrusted input: the scenario loader and the ground station's journal
# (fuzz/*.cpp). Each runs for SECONDS (default 600) from its committed seed
# corpus (fuzz/corpus/<name>/); what it adds goes to build-fuzz/corpus/<name>/,
# and a crash is written to build-fuzz/crash-<name>-* (make it a regression
# test: tests/test_fuzz_regressions.cpp). Not part of CI.
# Usage: scripts/fuzz.sh [SECONDS] [name ...]      (names: scenario journal)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(scenario journal)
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
for name in "${names[@]}"; do
  case $name in
    scenario) build scenario core/scenario.cpp core/json.cpp core/digest.cpp core/stats.cpp -lyaml-cpp ;;
    journal) build journal ground_station/journal.cpp ;;
    *) echo "fuzz.sh: unknown harness '$name'; allowed: scenario journal" >&2; exit 2 ;;
  esac
  mkdir -p "$out/corpus/$name"
  echo "== $name: $seconds s ($(date -u '+%F %H:%M UTC'))"
  (cd "$out" && ./"fuzz_$name" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
     -artifact_prefix="crash-$name-" -print_final_stats=1 "corpus/$name" "../fuzz/corpus/$name") 2>&1 |
    grep -E "^#[0-9]+.*(DONE|INITED)|stat::|ERROR|SUMMARY|crash-" || true
  ls "$out"/crash-"$name"-* 2>/dev/null && { echo "fuzz.sh: $name crashed (see above)"; exit 1; }
done
echo "fuzz.sh: no crash"
