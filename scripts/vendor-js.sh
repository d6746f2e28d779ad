#!/usr/bin/env bash
# Refreshes the JavaScript that scriber's HTML report embeds (crates/scriber-cli/assets/js/)
# from the npm registry: three.js with its OrbitControls and wide lines (LineSegments2), bundled by esbuild into one
# minified script that defines `window.THREE` (no ES module imports, so it can be inlined),
# and uPlot's minified IIFE build and stylesheet. Licences and versions are copied beside
# them. Needs node and npm; building scriber does not (the files are committed and embedded
# with include_str!).
#
#   scripts/vendor-js.sh                 # the pinned versions below
#   THREE_VERSION=0.188.0 scripts/vendor-js.sh
set -euo pipefail
cd "$(dirname "$0")/.."
THREE_VERSION=${THREE_VERSION:-0.187.0}
UPLOT_VERSION=${UPLOT_VERSION:-1.6.32}
ESBUILD_VERSION=${ESBUILD_VERSION:-0.25.12}
dest=crates/scriber-cli/assets/js
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

(
    cd "$work"
    npm init -y >/dev/null
    npm install --no-audit --no-fund --silent \
        "three@$THREE_VERSION" "uplot@$UPLOT_VERSION" "esbuild@$ESBUILD_VERSION"
    cat > entry.js <<'JS'
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
window.THREE = Object.assign({ OrbitControls, LineSegments2, LineSegmentsGeometry, LineMaterial }, THREE);
JS
    # The platform binary directly: npm may skip esbuild's install script.
    esbuild=$(ls node_modules/@esbuild/*/bin/esbuild | head -n 1)
    "$esbuild" entry.js --bundle --format=iife --minify \
        --legal-comments=none --outfile=three.bundle.min.js
)

mkdir -p "$dest"
{
    echo "/* three.js $THREE_VERSION with OrbitControls and LineSegments2, https://threejs.org, MIT licence (three.LICENSE) */"
    cat "$work/three.bundle.min.js"
} > "$dest/three.min.js"
cp "$work/node_modules/three/LICENSE" "$dest/three.LICENSE"
{
    echo "/* uPlot $UPLOT_VERSION, https://github.com/leeoniya/uPlot, MIT licence (uPlot.LICENSE) */"
    cat "$work/node_modules/uplot/dist/uPlot.iife.min.js"
} > "$dest/uPlot.min.js"
cp "$work/node_modules/uplot/dist/uPlot.min.css" "$dest/uPlot.min.css"
cp "$work/node_modules/uplot/LICENSE" "$dest/uPlot.LICENSE"
cat > "$dest/VERSIONS" <<TXT
three $THREE_VERSION (bundled with its examples/jsm/controls/OrbitControls.js and examples/jsm/lines/{LineSegments2,LineSegmentsGeometry,LineMaterial}.js by esbuild $ESBUILD_VERSION)
uplot $UPLOT_VERSION (dist/uPlot.iife.min.js, dist/uPlot.min.css)
refreshed by scripts/vendor-js.sh
TXT
# The files are inlined into <script> elements, which a literal "</script" would end.
if grep -l '</script' "$dest"/*.js; then
    echo "error: a vendored script contains </script" >&2
    exit 1
fi
ls -l "$dest"
