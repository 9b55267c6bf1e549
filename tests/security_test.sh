#!/bin/bash
# A secured run (swarm run --secure DIR) gives the digest of the unsecured
# model, also with --respawn and its ground station killed once; the scenario
# key dds.security secures it too; and an identity whose
# permissions were tampered with or left unsigned, or whose certificate has
# expired, is refused at start with an error naming the file and the reason.
#
#   security_test.sh <swarm> <source-dir> <pki-dir> <out-dir> <domain>
set -euo pipefail
swarm=$1 source=$2 pki=$3 out=$4 domain=$5
scenario=$source/scenarios/default.yaml
bin=$(dirname "$swarm")
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }

expected=$("$swarm" episode "$scenario" --episodes 2 | grep '^digest')
secured=$("$swarm" run "$scenario" --episodes 2 --domain "$domain" --quiet --secure "$pki")
grep -q "secured with $pki" <<<"$secured" || fail "the summary does not say the run is secured:"$'\n'"$secured"
[ "$(grep '^digest' <<<"$secured")" = "$expected" ] || fail "secured: $(grep '^digest' <<<"$secured"), in process: $expected"
echo "secured run: $expected, as in process"

by_key=$("$swarm" run "$scenario" --episodes 1 --domain "$domain" --quiet --set "dds.security=$pki")
grep -q "secured with $pki" <<<"$by_key" || fail "dds.security did not secure the run:"$'\n'"$by_key"
echo "dds.security secures the run too"

# Secured and supervised: the ground station killed once, started again with
# its identity, recovering from its journal; the digest is unchanged.
"$swarm" run "$scenario" --episodes 2 --domain "$domain" --quiet --secure "$pki" --respawn --decision-delay-ms 2 \
  >"$out/respawn.txt" 2>"$out/respawn.err" &
run=$!
sleep 1.2
pkill -KILL -f "swarm-gs .*--domain $domain( |$)" || fail "no ground station to kill"
wait $run || fail "secured --respawn run failed: $(cat "$out/respawn.err")"
grep -q "restarted (--respawn): swarm-gs" "$out/respawn.txt" || fail "no restart in: $(cat "$out/respawn.txt")"
[ "$(grep '^digest' "$out/respawn.txt")" = "$expected" ] || fail "secured --respawn: $(grep '^digest' "$out/respawn.txt")"
echo "secured, ground station killed and restarted (--respawn): digest unchanged"

# A copy of the PKI with one of agent 1's files spoiled by `$2`; the run and
# a hand-started agent must both refuse it, naming the file and the reason.
refused() {
  local name=$1 spoil=$2 file=$3 reason=$4 copy=$out/$1
  cp -r "$pki" "$copy"
  (cd "$copy" && eval "$spoil")
  local said rc=0
  said=$("$swarm" run "$scenario" --domain "$domain" --quiet --secure "$copy" 2>&1) || rc=$?
  [ "$rc" -ne 0 ] || fail "$name: swarm run started"
  grep -qF "$copy/$file: $reason" <<<"$said" || fail "$name: expected '$copy/$file: $reason' in: $said"
  rc=0
  said=$(timeout 20 "$bin/swarm-agent" --uav 1 --domain "$domain" --secure "$copy" 2>&1) || rc=$?
  [ "$rc" -eq 1 ] || fail "$name: swarm-agent exited $rc"
  grep -qF "$copy/$file: $reason" <<<"$said" || fail "$name: swarm-agent said: $said"
  echo "$name: refused: $(grep -oF "$file: $reason" <<<"$said")"
}
refused tampered "sed -i 's|uav/1<|uav/2<|' agent-1/permissions.p7s" agent-1/permissions.p7s "its signature does not verify"
refused unsigned "cp agent-1/permissions.xml agent-1/permissions.p7s" agent-1/permissions.p7s "not signed"
refused expired "openssl req -new -key agent-1/key.pem -subj /O=swarm-dds/CN=agent-1 -out agent-1/request.csr 2>/dev/null &&
  openssl x509 -req -in agent-1/request.csr -CA ca/identity_ca.pem -CAkey ca/identity_ca.key -CAcreateserial -days -1 \
    -out agent-1/cert.pem 2>/dev/null" agent-1/cert.pem "certificate has expired"
refused missing "rm agent-1/key.pem" agent-1/key.pem "missing"
