#!/usr/bin/env bash
# Installs the pinned npm packages of the Foxglove-compatibility tests
# (package.json + package-lock.json here) into DEST/node_modules with
# `npm ci`, once per lock-file change. DEST is in the build tree (git-ignored).
set -euo pipefail
src=$(cd "$(dirname "$0")" && pwd)
dest=${1:?usage: install.sh DEST}
mkdir -p "$dest"
if [ -d "$dest/node_modules" ] && cmp -s "$src/package-lock.json" "$dest/.installed-lock.json"; then
  exit 0
fi
command -v npm >/dev/null || { echo "install.sh: npm not found (scripts/ensure_deps installs it)" >&2; exit 1; }
cp "$src/package.json" "$src/package-lock.json" "$dest/"
rm -f "$dest/.installed-lock.json"
(cd "$dest" && npm ci --no-audit --no-fund --loglevel=error)
cp "$src/package-lock.json" "$dest/.installed-lock.json"
