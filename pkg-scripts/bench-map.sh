#!/usr/bin/env bash
# A map of sweeps timed natively (`railvib sweep --vary`, one thread per core) and in headless
# Chromium (the page's pool of module workers), one after the other on this machine. Prints
# both wall times, the permissible speed per value, and whether the browser's map.csv and
# map.json agree with the command line's (labels, flags and verdicts equal, numbers within
# 1e-6 relative; map.json without its run_time_s and threads).
#   bash pkg-scripts/bench-map.sh      the depot chart of the Table 1 car: flat length
#                                      20–120 mm, speeds 10:160:10 km/h, the default limits
#   VARY=flats.0.length_m=0.03,0.09 SPEEDS=40:80:40 SETS="track.rail_model=local" \
#       bash pkg-scripts/bench-map.sh  a quicker one (SETS: space-separated path=value)
#   DEPOT_SVG=docs/depot-table1.svg bash pkg-scripts/bench-map.sh   also saves the page's
#                                      depot chart as SVG
# Assumes setup.sh's tools; builds www/pkg and the native binary (release) if needed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$RAILVIB_ROOT"
SPEEDS="${SPEEDS:-10:160:10}"
VARY="${VARY:-flats.0.length_m=0.02:0.12:0.02}"
SETS="${SETS:-}"
export SPEEDS VARY SETS
[ -f www/pkg/railvib_bg.wasm ] || bash pkg-scripts/build.sh wasm
cargo build --release --quiet --bin railvib

OUT=$(mktemp -d)
SERVER_PID=
cleanup() {
    if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; fi
    rm -rf "$OUT"
}
trap cleanup EXIT

set_args=()
for s in $SETS; do set_args+=(--set "$s"); done
start=$(date +%s.%N)
target/release/railvib sweep --speeds "$SPEEDS" --vary "$VARY" "${set_args[@]}" --out "$OUT/native" 2>"$OUT/native.log"
end=$(date +%s.%N)
threads=$(node -e 'console.log(require(process.argv[1]).threads)' "$OUT/native/map.json")
printf 'native map %s × %s: wall %.2f s on %s thread(s) (railvib sweep --vary, incl. start-up and writing)\n' \
    "$VARY" "$SPEEDS" "$(echo "$end - $start" | bc)" "$threads"
node -e '
const m = require(process.argv[1]);
for (const p of m.points) console.log(`  ${m.spec.vary.map((v, i) => `${v.path} = ${p.values[i]}`).join(", ")}: permissible ${p.permissible_speed_km_per_h ?? "none"} km/h, binding ${p.binding_limit ?? "none"}${p.first_failing_speed_km_per_h != null ? ` at ${p.first_failing_speed_km_per_h} km/h` : ""}`);
' "$OUT/native/map.json"

node pkg-scripts/static_server.mjs --root www --port 0 >"$OUT/server.out" 2>&1 &
SERVER_PID=$!
BASE_URL=
for _ in $(seq 1 100); do
    BASE_URL=$(sed -nE 's/^serving .* at (http:[^ ]+)$/\1/p' "$OUT/server.out")
    [ -n "$BASE_URL" ] && break
    sleep 0.1
done
[ -n "$BASE_URL" ] || { cat "$OUT/server.out" >&2; exit 1; }
[ -z "${DEPOT_SVG:-}" ] || DEPOT_SVG=$(realpath -m "$DEPOT_SVG")
BASE_URL="$BASE_URL" NATIVE_DIR="$OUT/native" DEPOT_SVG="${DEPOT_SVG:-}" node tests/e2e/bench-map.mjs
