#!/usr/bin/env bash
# Opens scriber's report.html in a real browser (Debian's chromium, headless) and checks it:
# no console errors, no network requests, the 3D replay renders and advances when played,
# hovering a torque plot moves the arm, #t= opens at that time, the screenshot is not blank.
# Checks the default scenario's report and an example's.
#
#   scripts/browser-test/run.sh                      # builds scriber (release) and checks
#   SCREENSHOT=docs/report.png scripts/browser-test/run.sh   # also saves the default's screenshot
#
# Needs node and npm (playwright-core is installed here from npm; it drives the system
# chromium, it downloads no browser). Installs chromium with apt-get when it is missing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

if ! command -v chromium >/dev/null 2>&1; then
    echo "== installing chromium"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq chromium >/dev/null
fi
export CHROMIUM="${CHROMIUM:-$(command -v chromium)}"

if [ ! -d "$here/node_modules/playwright-core" ]; then
    (cd "$here" && npm install --no-audit --no-fund --silent)
fi

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cd "$root"
cargo build --release --quiet -p scriber-cli
scriber="$root/target/release/scriber"
"$scriber" draw --quiet --out "$out/default" 2>/dev/null
"$scriber" draw examples/whiteboard-ur5e.toml --quiet --out "$out/whiteboard" 2>/dev/null
ls -l "$out/default/report.html" "$out/whiteboard/report.html"

shot=()
if [ -n "${SCREENSHOT:-}" ]; then
    shot=(--screenshot "$(realpath -m "$SCREENSHOT")")
fi
node "$here/check.mjs" "${shot[@]}" "$out/default/report.html" "$out/whiteboard/report.html"
