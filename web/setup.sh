#!/usr/bin/env bash
# Installs what the web build and its browser test need (idempotent):
# Debian's Rust with the wasm32 backend and std sources (rustup here cannot add the
# wasm32 target), lld, chromium; wasm-bindgen-cli at exactly the version in Cargo.lock;
# the npm packages of the browser test. wasm-bindgen-cli goes into a folder of this
# machine's (web/tools.sh), not of the clone: a new clone on the same machine finds it.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
source "$ROOT/web/tools.sh"

# Installed, not merely known to dpkg (a removed package keeps its configuration).
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
need=()
for p in rustc-web cargo-web rust-web-src rust-web-llvm lld-22 chromium fonts-dejavu-core; do
    installed "$p" || need+=("$p")
done
if ((${#need[@]})); then
    echo "installing ${need[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

WBG_VER=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/,""); print}' "$ROOT/Cargo.lock")
if ! "$TOOLS/bin/wasm-bindgen" --version 2>/dev/null | grep -qx "wasm-bindgen $WBG_VER"; then
    echo "installing wasm-bindgen-cli $WBG_VER (a few minutes, once)" >&2
    # Not --locked: the CLI's own lock pins a crate version the registry lacks.
    cargo install wasm-bindgen-cli --version "$WBG_VER" --root "$TOOLS" >&2
fi

if [ ! -d "$ROOT/web/node_modules/playwright-core" ]; then
    (cd "$ROOT/web" && npm ci --no-audit --no-fund >&2)
fi
