#!/usr/bin/env bash
# Builds the release WebAssembly bundle into web/dist/ (index.html, bernstein.js,
# bernstein_bg.wasm). Usage:
#   web/build.sh          the bundle to ship: optimised for size with whole-program LTO
#   web/build.sh --test   the same code built for the browser test: optimised for speed
#                         without LTO, several code-generation units (a fraction of the
#                         build time; a larger file)
# WASM_OPT=1 also runs binaryen's wasm-opt; KEEP_NAMES=1 keeps the functions' names.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
profile=ship
case "${1:-}" in
    "") ;;
    --test) profile=test ;;
    *) echo "web/build.sh: unknown option \`$1\` (--test or nothing)" >&2; exit 2 ;;
esac
bash "$ROOT/web/setup.sh"
source "$ROOT/web/tools.sh"
DIST="$ROOT/web/dist"

# Debian's toolchain, named explicitly (rustup's proxies come first on PATH).
export RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1
export CARGO_TARGET_DIR="$ROOT/target/wasm-simd"
[ "$profile" = test ] && CARGO_TARGET_DIR="$ROOT/target/wasm-test"
# WebAssembly's 128-bit SIMD (every current browser; index.html checks for it): egui's
# glyph rasteriser (vello_cpu) uses it, and the first frame is laid out 50–80 ms sooner in
# headless chromium (the experiments' times in the page did not change measurably).
export RUSTFLAGS="-C target-feature=+simd128"
if [ "$profile" = ship ]; then
    # Small and fast: whole-program optimisation for size, only for this build.
    export CARGO_PROFILE_RELEASE_OPT_LEVEL=s CARGO_PROFILE_RELEASE_LTO=fat \
           CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 CARGO_PROFILE_RELEASE_PANIC=abort \
           CARGO_PROFILE_RELEASE_DEBUG=false
else
    # The browser test's: the same code, optimised for speed, quick to build.
    export CARGO_PROFILE_RELEASE_OPT_LEVEL=2 CARGO_PROFILE_RELEASE_LTO=off \
           CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 CARGO_PROFILE_RELEASE_PANIC=abort \
           CARGO_PROFILE_RELEASE_DEBUG=false CARGO_PROFILE_RELEASE_INCREMENTAL=false
fi
# The crate's own single code-generation unit (Cargo.toml) is the shipped bundle's.
config=()
[ "$profile" = test ] && config=(--config 'profile.release.package.bernstein.codegen-units=16')
cd "$ROOT"
/usr/bin/cargo "${config[@]}" rustc --lib --release --target wasm32-unknown-unknown --crate-type cdylib \
    -Zbuild-std=std,panic_abort
WASM="$CARGO_TARGET_DIR/wasm32-unknown-unknown/release/bernstein.wasm"
rm -rf "$DIST"
mkdir -p "$DIST"
# KEEP_NAMES=1 keeps the functions' names (for profiles: web/startup_cpu.mjs).
strip=(--remove-name-section)
[ "${KEEP_NAMES:-0}" = 1 ] && strip=()
"$TOOLS/bin/wasm-bindgen" --target web --no-typescript "${strip[@]}" \
    --remove-producers-section --out-dir "$DIST" "$WASM"
if [ "${WASM_OPT:-0}" = 1 ]; then
    # Debian's binaryen 108 breaks the output; npm's binaryen works.
    (cd "$ROOT/web" && npx --yes binaryen@132 -O2 "$DIST/bernstein_bg.wasm" -o "$DIST/bernstein_bg.wasm") \
        || (cd "$ROOT/web" && npx --yes -p binaryen@132 wasm-opt -O2 "$DIST/bernstein_bg.wasm" -o "$DIST/bernstein_bg.wasm")
fi
cp "$ROOT/index.html" "$DIST/"
raw=$(stat -c %s "$DIST/bernstein_bg.wasm")
gz=$(gzip -9 -c "$DIST/bernstein_bg.wasm" | wc -c)
echo "web/dist: bernstein_bg.wasm $((raw / 1024)) KiB raw, $((gz / 1024)) KiB gzipped"
