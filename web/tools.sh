# Sourced by web/setup.sh and web/build.sh: where this machine keeps the web build's
# tools (wasm-bindgen-cli). A folder of the machine's, not of the clone, so that a new
# clone (every CI run) finds the tools a former one installed: $BERNSTEIN_TOOLS, else
# $XDG_CACHE_HOME/bernstein, else ~/.cache/bernstein.
TOOLS="${BERNSTEIN_TOOLS:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/bernstein}/web-tools"
