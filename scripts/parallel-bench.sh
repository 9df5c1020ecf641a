#!/usr/bin/env bash
# The paper's evaluation in N shards through GNU parallel, then merged.
#
#   scripts/parallel-bench.sh N OUT [BENCH OPTIONS...]
#
# runs `pickmilp bench BENCH OPTIONS --shard K/N --out OUT/shard-K` for K = 0..N-1 through
# GNU parallel, then `pickmilp bench merge OUT/merged OUT/shard-*`. A shard that stopped
# resumes when the script is run again with the same arguments. Environment:
#   PICKMILP       the pickmilp binary (default: `pickmilp` on PATH, else target/release/pickmilp)
#   PARALLEL_ARGS  options for GNU parallel, e.g. "--jobs 1" (the default: one shard per core)
#                  or "--sshlogin 4/node1,4/node2 --jobs 1"; over ssh every host needs PICKMILP
#                  at the same path and OUT on a file system they all share.
# Shards that run at the same time on one machine contend for its cores (the merged summary
# says so); for timings comparable with the paper's, run one shard per core at most.
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: $0 N OUT [BENCH OPTIONS...]" >&2
  exit 2
fi
shards=$1
out=$2
shift 2
case $shards in
  '' | *[!0-9]* | 0) echo "$0: N must be a whole number of shards, at least 1, got '$shards'" >&2; exit 2 ;;
esac
for arg in "$@"; do
  case $arg in
    --out | --out=* | --shard | --shard=*)
      echo "$0: give OUT as the second argument; the script sets --out and --shard itself" >&2
      exit 2 ;;
  esac
done
if ! command -v parallel >/dev/null; then
  echo "$0: GNU parallel is missing; run: sudo apt-get install -y parallel" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
pickmilp=${PICKMILP:-$(command -v pickmilp || echo "$root/target/release/pickmilp")}
if [ ! -x "$pickmilp" ]; then
  echo "$0: no pickmilp at $pickmilp; build it (cargo build --release -p pickmilp-cli) or set PICKMILP" >&2
  exit 2
fi
mkdir -p "$out"
# shellcheck disable=SC2086 # PARALLEL_ARGS is a list of options.
parallel --will-cite --halt now,fail=1 ${PARALLEL_ARGS:-} \
  "$pickmilp" bench "$@" --shard "{}/$shards" --out "$out/shard-{}" \
  ::: $(seq 0 $((shards - 1)))
dirs=()
for k in $(seq 0 $((shards - 1))); do dirs+=("$out/shard-$k"); done
rm -rf "$out/merged"
"$pickmilp" bench merge "$out/merged" "${dirs[@]}"
