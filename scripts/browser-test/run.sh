#!/usr/bin/env bash
# Opens scriber's report.html in a real browser (Debian's chromium, headless) and checks it:
# with WebGL (software GL): no console errors, no network requests, the 3D replay renders and
# advances when played, the TCP axes are drawn and labelled at the pen tip, hovering a torque
# plot moves the arm, #t= opens at that time, the screenshot is not blank; with WebGL off, and
# with a 3D renderer that fails to start: no page error, a message in the 3D view's place,
# and the banner, tables, plots, drawing, slider and Play all work. Checks the default
# scenario's report and an example's.
#
#   scripts/browser-test/run.sh                      # builds scriber (release) and checks
#   SCREENSHOT=docs/report.png scripts/browser-test/run.sh   # also saves the default's screenshot
#   SHOTS=/tmp/shots scripts/browser-test/run.sh     # and a full-page screenshot of every run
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
scriber="${CARGO_TARGET_DIR:-$root/target}/release/scriber"
"$scriber" draw --quiet --out "$out/default" 2>/dev/null
"$scriber" draw examples/whiteboard-ur5e.toml --quiet --out "$out/whiteboard" 2>/dev/null
ls -l "$out/default/report.html" "$out/whiteboard/report.html"

shot=()
if [ -n "${SCREENSHOT:-}" ]; then
    shot=(--screenshot "$(realpath -m "$SCREENSHOT")")
fi
if [ -n "${SHOTS:-}" ]; then
    shot+=(--shots "$(realpath -m "$SHOTS")")
fi
node "$here/check.mjs" "${shot[@]}" "$out/default/report.html" "$out/whiteboard/report.html"
