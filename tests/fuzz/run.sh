#!/usr/bin/env bash
# run.sh TARGET CORPUS: TARGET for SHAKELAB_FUZZ_SECONDS (default 25) from a
# copy of the seed corpus CORPUS (the seeds in the tree are never written),
# then its figures. A crash, a leak or a timeout fails, and the input that
# did it is printed (base64) to be saved into CORPUS and fixed.
set -uo pipefail
target=$(realpath "$1") corpus=$(realpath "$2") seconds=${SHAKELAB_FUZZ_SECONDS:-25}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$corpus" "$work/corpus"
cd "$work" || exit 1
"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    corpus >log 2>&1
rc=$?
execs=$(awk '/stat::number_of_executed_units/ { print $2 }' log)
cov=$(grep -o 'cov: [0-9]*' log | tail -1)
echo "$(basename "$target"): ${execs:-?} executions in $seconds s, ${cov:-cov: ?}, corpus $(ls corpus | wc -l) inputs"
if [ $rc -ne 0 ]; then
    tail -60 log
    for f in crash-* leak-* timeout-* oom-*; do
        [ -e "$f" ] && { echo "== $f (base64)"; base64 "$f"; }
    done
    exit 1
fi
