#!/usr/bin/env bash
# Rebuild tubejoin/preview/assets/three.min.js, the part of three.js the viewer page uses,
# from the pinned releases below (npm registry), with its licence beside it. Run by hand when
# the pin changes; CI does not run it (the bundle is committed, so a page needs no network).
set -euo pipefail
cd "$(dirname "$0")/.."
THREE=0.187.0
ESBUILD=0.25.12
assets="$PWD/tubejoin/preview/assets"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
npm install --no-save --no-package-lock --silent "three@$THREE" "esbuild@$ESBUILD"
cat > entry.js <<'JS'
export {
  AmbientLight, Box3, BufferAttribute, BufferGeometry, Color, DirectionalLight, DoubleSide,
  Group, Line, LineBasicMaterial, LineLoop, LineSegments, Mesh, MeshStandardMaterial,
  PerspectiveCamera, Scene, Sphere, Vector3, WebGLRenderer, WireframeGeometry,
} from 'three';
export { OrbitControls } from 'three/addons/controls/OrbitControls.js';
export { toCreasedNormals } from 'three/addons/utils/BufferGeometryUtils.js';
JS
node_modules/.bin/esbuild entry.js --bundle --minify --format=iife --global-name=THREE \
    --legal-comments=none --outfile=bundle.js --log-level=warning
{
    echo "/* three.js $THREE (https://threejs.org), MIT licence: LICENSE-three.txt beside this file."
    echo "   The classes tubejoin's viewer uses, bundled by esbuild $ESBUILD: .ci/vendor-three.sh */"
    cat bundle.js
} > "$assets/three.min.js"
cp node_modules/three/LICENSE "$assets/LICENSE-three.txt"
printf '{"name": "three", "version": "%s", "license": "MIT", "bundler": "esbuild %s"}\n' \
    "$THREE" "$ESBUILD" > "$assets/three.json"
ls -l "$assets/three.min.js"
