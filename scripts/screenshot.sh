#!/usr/bin/env bash
# Serve a recording with the official Rerun viewer (rerun --serve-web) and
# take a screenshot of what a user sees, in headless Chromium.
#
#   scripts/screenshot.sh [RECORDING.rrd] [OUT.png]
#
# Defaults: records `land --legs 4 --tilt 10` to out/readme.rrd and writes
# docs/landing.png. Needs: the rerun command (pip install rerun-sdk==0.36.3,
# e.g. in .venv), Debian's chromium, and node with playwright-core
# (installed here into scripts/node_modules on first use).
set -euo pipefail
cd "$(dirname "$0")/.."

RRD=${1:-out/readme.rrd}
PNG=${2:-docs/landing.png}
RERUN=${RERUN:-$(command -v rerun || echo .venv/bin/rerun)}

if [ $# -eq 0 ]; then
  cargo run --release --quiet -- land --legs 4 --tilt 10 --rrd "$RRD" >/dev/null
fi
command -v chromium >/dev/null || { echo "needs Debian's chromium: apt-get install chromium" >&2; exit 2; }
[ -x "$RERUN" ] || { echo "needs the rerun command: pip install rerun-sdk==0.36.3" >&2; exit 2; }
[ -d scripts/node_modules/playwright-core ] || (cd scripts && npm install --silent --no-save playwright-core >/dev/null)

mkdir -p "$(dirname "$PNG")"
# In its own process group: the pip `rerun` is a wrapper around the real
# binary, and killing the wrapper alone would leave the server running.
setsid "$RERUN" --serve-web --web-viewer-port 9090 --port 9876 --bind 127.0.0.1 "$RRD" >/tmp/rerun-serve.log 2>&1 &
SERVER=$!
trap 'kill -- -$SERVER 2>/dev/null || true' EXIT
sleep 5
node scripts/screenshot.mjs \
  "http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy" "$PNG" "${WAIT:-45}"
echo "wrote $PNG"
