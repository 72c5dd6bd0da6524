#!/usr/bin/env bash
# Runs one scenario as the multi-process simulation: react_sim_bridge, react_manager and one
# react_agent per robot of the scenario, as separate processes talking over Fast DDS (and CAN
# on each robot's user-space bus). The same topology as deploy/docker, as plain processes.
#
#   tools/launch/run_simulation.sh SCENARIO [options]
#
# Options:
#   --out DIR          logs (DIR/logs/*.log), metrics.json and formation_error.csv (default out/)
#   --render           also write DIR/demo.mp4, DIR/demo.png and DIR/formation_error.png
#   --json             print the metrics as JSON (default: a table)
#   --bin DIR          where the executables are (default: build/bin next to this repository)
#   --config FILE      react.yaml (default: config/react.yaml of this repository)
#   --max-duration S   end the run after S seconds (default: the scenario's duration)
#   --log-level L      every process's log level (default info)
#
# It ends when the sim_bridge ends the run (goal reached and settled, or out of time), stops the
# other processes with SIGTERM and exits with the sim_bridge's code. Ctrl-C stops everything.
# Set REACT_DOMAIN_ID to keep two runs on one host apart.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
die() { printf 'run_simulation: error: %s\n' "$*" >&2; exit 2; }
usage() { sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

scenario=""
out="out"
render=0
json=0
bin="$ROOT/build/bin"
config="$ROOT/config/react.yaml"
max_duration=0
log_level=info
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --render) render=1; shift ;;
    --json) json=1; shift ;;
    --bin) bin="${2:?--bin needs a directory}"; shift 2 ;;
    --config) config="${2:?--config needs a file}"; shift 2 ;;
    --max-duration) max_duration="${2:?--max-duration needs seconds}"; shift 2 ;;
    --log-level) log_level="${2:?--log-level needs a level}"; shift 2 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [[ -z "$scenario" ]] || die "one scenario only (got '$scenario' and '$1')"; scenario="$1"; shift ;;
  esac
done
[[ -n "$scenario" ]] || { usage >&2; die "no scenario given"; }
[[ -f "$scenario" ]] || die "scenario $scenario does not exist"
[[ -f "$config" ]] || die "config $config does not exist"
for exe in react_sim_bridge react_manager react_agent; do
  [[ -x "$bin/$exe" ]] || die "$bin/$exe is missing: build first (./react build)"
done

mkdir -p "$out/logs"
robots="$("$bin/react_sim_bridge" --scenario "$scenario" --print-robots)"
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    local alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

common=(--config "$config" --log-level "$log_level")
for id in $robots; do
  "$bin/react_agent" "${common[@]}" --robot-id "$id" >"$out/logs/agent_$id.log" 2>&1 &
  pids+=($!)
done
"$bin/react_manager" "${common[@]}" --scenario "$scenario" >"$out/logs/manager.log" 2>&1 &
pids+=($!)

bridge=("$bin/react_sim_bridge" "${common[@]}" --scenario "$scenario" --output "$out"
        --max-duration "$max_duration")
[[ $render -eq 1 ]] && bridge+=(--render "$out")
[[ $json -eq 1 ]] && bridge+=(--json)
printf 'run_simulation: %s with robots %s (logs in %s/logs)\n' "$scenario" "$robots" "$out" >&2
set +e
"${bridge[@]}" 2>"$out/logs/sim_bridge.log"
code=$?
set -e
exit $code
