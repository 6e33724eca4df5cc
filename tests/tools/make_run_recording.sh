#!/usr/bin/env bash
# The `mapunc run` recording the bag tests read (tests/tools/cmd_bag_test.cpp),
# made once per ctest invocation: a generated 6 s drive played through the
# three services on DDS domain DOMAIN, into OUT (recording.db3, recording.mcap).
set -euo pipefail
bin=${1:?usage: make_run_recording.sh BIN_DIR OUT DOMAIN}
out=${2:?}
domain=${3:?}
rm -rf "$out"
mkdir -p "$out"
"$bin/mapunc" synth --out "$out/drive" --seed 7 --scenes 1 --duration-s 6 > "$out/synth.log" 2>&1 \
  || { echo "mapunc synth failed; see $out/synth.log" >&2; exit 1; }
"$bin/mapunc" run --drive "$out/drive" --out "$out/run" --domain-id "$domain" \
  --no-figures --no-ablation > "$out/run.log" 2>&1 \
  || { echo "mapunc run failed; see $out/run.log" >&2; tail -20 "$out/run.log" >&2; exit 1; }
ls -l "$out/run/recording.db3" "$out/run/recording.mcap"
