#!/usr/bin/env bash
# Builds the viewer's web app into OUT: npm ci when node_modules does not match the lock file, then
# vite build. Usage: build.sh OUT
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${1:?usage: build.sh OUT}"
cd "$here"
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
npx --no-install vite build --outDir "$out" --emptyOutDir
