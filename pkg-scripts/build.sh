#!/usr/bin/env bash
# Release build: the wasm module and its JS glue into www/pkg/ (wasm-pack, --target web,
# with 128-bit SIMD, see .cargo/config.toml; no wasm-opt pass, see Cargo.toml), and the native
# command line target/release/railvib.
#   bash pkg-scripts/build.sh          both
#   bash pkg-scripts/build.sh wasm     only www/pkg/ (what the page and its tests need)
# Assumes the tools of setup.sh (serve.sh and test.sh run it first).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$RAILVIB_ROOT"

WHAT="${1:-all}"
case "$WHAT" in
    all | wasm) ;;
    *) say "usage: build.sh [wasm]"; exit 2 ;;
esac

timed "wasm-pack build (release, --target web)" \
    wasm-pack --quiet build --mode no-install --release --target web \
    --out-dir www/pkg --out-name railvib --no-pack
say "www/pkg/railvib_bg.wasm: $(stat -c %s www/pkg/railvib_bg.wasm) bytes, $(gzip -9c www/pkg/railvib_bg.wasm | wc -c) gzipped"
# The documentation and the source of this build, linked from the page's footer (not part of
# the offline copy): docs/*.md and README.md as text, and a tarball of the tracked sources.
mkdir -p www/pkg/docs
cp README.md docs/*.md www/pkg/docs/
tar --exclude='www/pkg' --sort=name --mtime='2000-01-01 00:00Z' --owner=0 --group=0 --numeric-owner \
    -czf www/pkg/railvib-source.tar.gz Cargo.toml Cargo.lock README.md clippy.toml package.json \
    package-lock.json webdriver.json src tests benches examples docs pkg-scripts www
say "www/pkg/railvib-source.tar.gz: $(stat -c %s www/pkg/railvib-source.tar.gz) bytes; www/pkg/docs: $(ls www/pkg/docs | wc -l) files"
# The build the page's offline copy belongs to (www/sw.js imports it): a hash of every file
# the page is made of, so that a new build replaces the whole copy at once.
stamp=$(cat www/*.html www/*.js www/*.css www/validation/study.json www/pkg/railvib.js \
    www/pkg/railvib_bg.wasm | sha256sum | cut -c1-16)
printf "// Written by pkg-scripts/build.sh: the build the offline copy (sw.js) belongs to.\nself.RAILVIB_BUILD = '%s';\n" \
    "$stamp" >www/pkg/build.js
say "www/pkg/build.js: build $stamp"
if [ "$WHAT" = all ]; then
    timed "cargo build --release (native command line)" cargo build --release --bin railvib --quiet
fi
