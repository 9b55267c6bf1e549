# Sourced by the supervision tests and scripts/soak.sh: the ground station's
# counts in a `swarm run` summary.
#   ground_counts "<summary>"  sets DUPLICATES, FUSED and ACKED (the sum of the
#   highest acknowledged sequence numbers); returns 1 when the line is missing.
ground_counts() {
  [[ "$1" =~ ([0-9]+)\ duplicates\ ignored,\ ([0-9]+)\ records\ fused,\ acknowledged\ sequence\ numbers\ sum\ to\ ([0-9]+) ]] ||
    return 1
  DUPLICATES=${BASH_REMATCH[1]} FUSED=${BASH_REMATCH[2]} ACKED=${BASH_REMATCH[3]}
}
