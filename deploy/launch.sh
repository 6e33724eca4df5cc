#!/usr/bin/env bash
# Runs the mapunc services by hand, without systemd: bridge, mapper and
# predictor as background processes on one DDS domain, logs in a directory,
# Ctrl-C (or SIGTERM) stops them all (SIGTERM, then SIGKILL after a timeout).
#
#   deploy/launch.sh [--env FILE] [--domain-id N] [--profiles FILE]
#                    [--participant-profile NAME] [--dds-naming native|ros2]
#                    [--dataroot DIR] [--version V]
#                    [--config-dir DIR] [--bin-dir DIR] [--log-dir DIR]
#                    [--only SERVICE[,SERVICE]] [-- EXTRA BRIDGE ARGS]
#
# Defaults: the environment file when given (same one the systemd units read),
# else a repository checkout: build/bin binaries, configs/*.yaml, the
# loopback profile configs/dds/localhost.xml, and data/default as the drive.
set -euo pipefail

here=$(cd "$(dirname "$(readlink -f "$0")")" && pwd)
root=$(cd "$here/.." && pwd)
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }

env_file=""; domain=""; profiles=""; participant=""; naming=""; dataroot=""; version=""
config_dir=""; bin_dir=""; log_dir=""; only="bridge,mapper,predictor"; extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --env) env_file=$2; shift 2 ;;
    --domain-id) domain=$2; shift 2 ;;
    --profiles) profiles=$2; shift 2 ;;
    --participant-profile) participant=$2; shift 2 ;;
    --dds-naming) naming=$2; shift 2 ;;  # else each service's dds.naming
    --dataroot) dataroot=$2; shift 2 ;;
    --version) version=$2; shift 2 ;;
    --config-dir) config_dir=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    --log-dir) log_dir=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "launch.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

if [ -n "$env_file" ]; then
  [ -r "$env_file" ] || { echo "launch.sh: cannot read $env_file" >&2; exit 2; }
  set -a; . "$env_file"; set +a
fi
# A repository checkout (build/bin, configs/) or an installed prefix
# (bin/mapunc-launch, etc/mapunc, share/mapunc).
if [ -d "$root/configs" ]; then
  def_bin=$root/build/bin; def_conf=$root/configs; def_data=$root
else
  def_bin=$here; def_conf=$root/etc/mapunc; def_data=$root/share/mapunc
fi
domain=${domain:-${MAPUNC_DOMAIN_ID:-0}}
profiles=${profiles:-${MAPUNC_DDS_PROFILES:-$def_data/configs/dds/localhost.xml}}
participant=${participant:-${MAPUNC_DDS_PARTICIPANT_PROFILE:-mapunc_localhost}}
dataroot=${dataroot:-${MAPUNC_DATAROOT:-$root/data/default}}
version=${version:-${MAPUNC_DRIVE_VERSION:-auto}}
bin_dir=${bin_dir:-$def_bin}
config_dir=${config_dir:-$def_conf}
log_dir=${log_dir:-${TMPDIR:-/tmp}/mapunc-launch-$domain}
mkdir -p "$log_dir"

pids=(); names=()
stop_all() {
  trap - INT TERM
  echo "launch.sh: stopping ${names[*]}"
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for _ in $(seq 1 50); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.2
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap 'stop_all; exit 130' INT
trap 'stop_all; exit 143' TERM

start() {  # start NAME ARGS...
  local name=$1; shift
  local exe="$bin_dir/mapunc-$name"
  [ -x "$exe" ] || { echo "launch.sh: $exe is missing (build first: scripts/build)" >&2; stop_all; exit 1; }
  "$exe" --config "$config_dir/$name.yaml" --domain-id "$domain" --dds-profiles "$profiles" \
    --dds-participant-profile "$participant" ${naming:+--dds-naming "$naming"} "$@" \
    >"$log_dir/$name.log" 2>&1 &
  pids+=($!); names+=("$name")
  echo "launch.sh: mapunc-$name pid $! (log $log_dir/$name.log)"
}

# Consumers first, so the bridge's first messages find their readers.
IFS=, read -r -a wanted <<<"$only"
for svc in predictor mapper bridge; do
  for w in "${wanted[@]}"; do
    [ "$w" = "$svc" ] || continue
    if [ "$svc" = bridge ]; then
      start bridge --dataroot "$dataroot" --version "$version" "${extra[@]}"
    else
      start "$svc"
    fi
  done
done
echo "launch.sh: domain $domain, profiles $profiles; check with: mapunc topic hz mapunc/map --domain-id $domain"

# Wait until one exits (e.g. the bridge at the end of a drive), then stop the rest.
status=0
wait -n "${pids[@]}" || status=$?
stop_all
exit $status
