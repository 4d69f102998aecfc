#!/usr/bin/env bash
# `railvib run` of the reference scenario (Table 1, 80 km/h, 10 s, german-low) on the fe and
# the local rail: the wall time of the whole command (start-up, engine, report, channels.csv
# and summary.json written) against its engine time (summary.json's run_time_s), best of RUNS
# (default 3) each, the binaries interleaved run by run so that they see the same load.
#   bash pkg-scripts/bench-run.sh                       target/release/railvib (built if needed)
#   BINS="old/railvib target/release/railvib" bash pkg-scripts/bench-run.sh   side by side
#   CHANNELS='body.*' bash pkg-scripts/bench-run.sh     with `--channels 'body.*'`
# Prints one line per binary and rail: best wall, best engine, their ratio (goal <= 1.15 on
# fe, <= 1.5 on local), the least time outside the engine (wall - engine of one run: start-up,
# report, files; less sensitive to the load than either) and the size of channels.csv.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$RAILVIB_ROOT"
RUNS="${RUNS:-3}"
if [ -z "${BINS:-}" ]; then
    cargo build --release --quiet --bin railvib
    BINS="$RAILVIB_ROOT/target/release/railvib"
fi
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
extra=()
[ -n "${CHANNELS:-}" ] && extra=(--channels "$CHANNELS")

declare -A wall engine rest size
for rail in fe local; do
    for _ in $(seq 1 "$RUNS"); do
        i=0
        for bin in $BINS; do
            dir="$OUT/$i-$rail"
            rm -rf "$dir"
            start=$(date +%s.%N)
            "$bin" run --out "$dir" --set irregularity.kind=german-low \
                --set track.rail_model="$rail" "${extra[@]}" 2>/dev/null
            end=$(date +%s.%N)
            w=$(echo "$end - $start" | bc)
            e=$(sed -nE 's/^ *"run_time_s": *([0-9.eE+-]+).*/\1/p' "$dir/summary.json" | head -n 1)
            key="$i-$rail"
            if [ -z "${wall[$key]:-}" ] || [ "$(echo "$w < ${wall[$key]}" | bc)" = 1 ]; then
                wall[$key]=$w
            fi
            if [ -z "${engine[$key]:-}" ] || [ "$(echo "$e < ${engine[$key]}" | bc)" = 1 ]; then
                engine[$key]=$e
            fi
            r=$(echo "$w - $e" | bc)
            if [ -z "${rest[$key]:-}" ] || [ "$(echo "$r < ${rest[$key]}" | bc)" = 1 ]; then
                rest[$key]=$r
            fi
            size[$key]=$(stat -c %s "$dir/channels.csv")
            i=$((i + 1))
        done
    done
done
for rail in fe local; do
    i=0
    for bin in $BINS; do
        key="$i-$rail"
        printf 'run %s %s: best wall %.3f s, best engine %.3f s, wall/engine %.2f, outside the engine %.3f s, channels.csv %.1f MB (best of %s)\n' \
            "$rail" "$bin" "${wall[$key]}" "${engine[$key]}" \
            "$(echo "${wall[$key]} / ${engine[$key]}" | bc -l)" "${rest[$key]}" \
            "$(echo "${size[$key]} / 1000000" | bc -l)" "$RUNS"
        i=$((i + 1))
    done
done
