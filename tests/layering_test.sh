#!/usr/bin/env bash
# The layering rule on the sources: no file of a core library (common, drive,
# synth, mapping, prediction, metrics, recording, viz) includes a header of
# the DDS layer (dds/...), generated IDL code or Fast DDS. The CMake check
# (cmake/CheckLayering.cmake) covers what they link.
set -euo pipefail
root=${1:?usage: layering_test.sh SOURCE_DIR}
cd "$root"
core=(common drive synth mapping prediction metrics recording viz)
pattern='^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](dds/|fastdds/|fastrtps/|fastcdr/|mapunc_[a-z]+(PubSubTypes)?\.h)'
if hits=$(grep -rnE "$pattern" "${core[@]}" --include='*.hpp' --include='*.cpp' --include='*.h'); then
  echo "core libraries include the DDS layer:"
  echo "$hits"
  exit 1
fi
# The check itself can fail: it finds an include planted in a copy.
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/mapping"; printf '#include "dds/participant.hpp"\n' >"$tmp/mapping/x.cpp"
grep -rqE "$pattern" "$tmp/mapping" || { echo "the include pattern misses a planted include"; exit 1; }
echo "no core library includes the DDS layer (${core[*]})"
