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
#   --agents-late S    start the processes in the reverse order, the agents S seconds after the
#                      sim_bridge and the manager (which waits for them)
#   Fault injection: AT counts from the run's start (the sim_bridge's "run started"), so that
#   a fault hits the same moment of the scenario however long discovery took; a run that ends
#   before it started gets none (said on stderr).
#   --kill-agent ID:AT[:BACK]
#                      SIGKILL robot ID's agent AT seconds into the run and, with BACK, start it
#                      again BACK seconds later (its exit by SIGKILL does not count as unclean)
#   --kill-manager AT[:BACK]
#                      SIGKILL the manager AT seconds into the run and, with BACK, start it
#                      again BACK seconds later: it resumes its formation from
#                      DIR/manager.state (react_manager --state)
#   --pause-bridge AT:FOR
#                      SIGSTOP the sim_bridge AT seconds into the run and SIGCONT it FOR seconds
#                      later (no states, scans or drives meanwhile)
#   --cut-agent ID:AT:FOR
#                      (with --netns) robot ID's agent's link down AT seconds into the run, up
#                      again FOR seconds later (its DDS and its CAN bus)
#   --print-commands   print each process's host name and command line, one per line
#                      ("agent3 /path/react_agent --config ... --robot-id 3"), and exit
#                      without starting anything (tests/system/compose_test.cpp compares
#                      them with deploy/docker)
#   --netns PREFIX     run every process in its own network namespace (needs root and `ip`),
#                      joined by veth pairs to one bridge on PREFIX.0/24 (e.g. 10.77.0), with
#                      UDP only between them: the topology of docker's bridge network, as
#                      separate hosts. Then the DDS profile must be UDP-only
#                      (config/dds/udp_only.xml) and every robot's UDP CAN bus in the fleet
#                      file must have udp_address: PREFIX.255 (the bridge's broadcast).
#
# It ends when the sim_bridge ends the run (goal reached and settled, or out of time), stops the
# other processes with SIGTERM and exits with the sim_bridge's code, or 3 if another process did
# not stop cleanly (exit 0 within 5 s of SIGTERM). Ctrl-C stops everything.
# Set REACT_DOMAIN_ID to keep two runs on one host apart.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
die() { printf 'run_simulation: error: %s\n' "$*" >&2; exit 2; }
usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; }

scenario=""
out="out"
render=0
json=0
bin="$ROOT/build/bin"
config="$ROOT/config/react.yaml"
max_duration=0
log_level=info
netns=""
agents_late=""
kill_agent=""
kill_manager=""
pause_bridge=""
cut_agent=""
print_commands=0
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
    --agents-late) agents_late="${2:?--agents-late needs seconds}"; shift 2 ;;
    --cut-agent) cut_agent="${2:?--cut-agent needs ID:AT:FOR}"; shift 2 ;;
    --pause-bridge) pause_bridge="${2:?--pause-bridge needs AT:FOR}"; shift 2 ;;
    --kill-agent) kill_agent="${2:?--kill-agent needs ID:AT[:BACK]}"; shift 2 ;;
    --kill-manager) kill_manager="${2:?--kill-manager needs AT[:BACK]}"; shift 2 ;;
    --netns) netns="${2:?--netns needs a subnet prefix like 10.77.0}"; shift 2 ;;
    --print-commands) print_commands=1; shift ;;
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

if [[ -n "$netns" ]]; then
  [[ "$netns" =~ ^[0-9]{1,3}\.[0-9]{1,3}\.[0-9]{1,3}$ ]] || die "--netns wants A.B.C, got '$netns'"
  [[ "$(id -u)" -eq 0 ]] || die "--netns needs root (network namespaces)"
  command -v ip >/dev/null || die "--netns needs ip (iproute2)"
fi

robots="$("$bin/react_sim_bridge" --scenario "$scenario" --print-robots)"

# Each process's command line: agent_command ID and manager_command set `argv`.
common=(--config "$config" --log-level "$log_level")
agent_command() { argv=("$bin/react_agent" "${common[@]}" --robot-id "$1"); }
manager_command() {
  argv=("$bin/react_manager" "${common[@]}" --scenario "$scenario" --state "$out/manager.state")
}
bridge_command=("$bin/react_sim_bridge" "${common[@]}" --scenario "$scenario" --output "$out"
                --max-duration "$max_duration")
[[ $render -eq 1 ]] && bridge_command+=(--render "$out")
[[ $json -eq 1 ]] && bridge_command+=(--json)
if [[ $print_commands -eq 1 ]]; then
  echo "sim ${bridge_command[*]}"
  manager_command; echo "manager ${argv[*]}"
  for id in $robots; do agent_command "$id"; echo "agent$id ${argv[*]}"; done
  exit 0
fi
mkdir -p "$out/logs"
[[ -z "$pause_bridge" || "$pause_bridge" =~ ^[0-9.]+:[0-9.]+$ ]] ||
  die "--pause-bridge: want AT:FOR, got $pause_bridge"
faults=0
for f in "$kill_agent" "$kill_manager" "$pause_bridge" "$cut_agent"; do
  [[ -z "$f" ]] || faults=$((faults + 1))
done
[[ $faults -le 1 ]] || die "--kill-agent, --kill-manager, --pause-bridge, --cut-agent: one at a time"
if [[ -n "$cut_agent" ]]; then
  [[ "$cut_agent" =~ ^[0-9]+:[0-9.]+:[0-9.]+$ ]] || die "--cut-agent: want ID:AT:FOR, got $cut_agent"
  [[ -n "$netns" ]] || die "--cut-agent needs --netns (each agent on a link of its own)"
  [[ " $robots " == *" ${cut_agent%%:*} "* ]] || die "--cut-agent: robot ${cut_agent%%:*} is not in the scenario"
fi
if [[ -n "$kill_agent" ]]; then
  [[ "$kill_agent" =~ ^[0-9]+:[0-9.]+(:[0-9.]+)?$ ]] || die "--kill-agent: want ID:AT[:BACK], got $kill_agent"
  [[ " $robots " == *" ${kill_agent%%:*} "* ]] || die "--kill-agent: robot ${kill_agent%%:*} is not in the scenario"
fi
[[ -z "$kill_manager" || "$kill_manager" =~ ^[0-9.]+(:[0-9.]+)?$ ]] ||
  die "--kill-manager: want AT[:BACK], got $kill_manager"
pids=()
bridge_pid=""
namespaces=()
tag="r$(( $$ % 100000 ))"

# One namespace per process, joined to the bridge br0 in a switch namespace of their own.
add_host() {  # NAME INDEX -> prints the namespace
  local name="$1" index="$2" ns="$tag-$1"
  ip netns add "$ns"
  namespaces+=("$ns")
  ip link add "${tag}a$index" type veth peer name "${tag}b$index"
  ip link set "${tag}a$index" netns "$ns"
  ip -n "$ns" link set "${tag}a$index" name eth0
  ip -n "$ns" addr add "$netns.$((index + 1))/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
  ip -n "$ns" route add default dev eth0
  ip link set "${tag}b$index" netns "$tag-sw"
  ip -n "$tag-sw" link set "${tag}b$index" master br0 up
}
setup_network() {
  ip netns add "$tag-sw"
  namespaces+=("$tag-sw")
  ip -n "$tag-sw" link add br0 type bridge
  ip -n "$tag-sw" link set br0 up
  local index=1 id
  add_host sim "$index"
  index=$((index + 1)); add_host manager "$index"
  for id in $robots; do index=$((index + 1)); add_host "agent$id" "$index"; done
}
# Replaces the calling (background) subshell by "$@" in the host NAME's namespace (or here
# without --netns), so that $! is the process itself and signals reach it.
on_host() {
  local name="$1"; shift
  if [[ -n "$netns" ]]; then exec ip netns exec "$tag-$name" "$@"; else exec "$@"; fi
}

# Stops whatever still runs, the sim_bridge too (a SIGTERM to this script alone reaches none of
# them; tests/interop stops its fleets that way).
cleanup() {
  local pid all=("${pids[@]}" $bridge_pid)
  for pid in "${all[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    local alive=0
    for pid in "${all[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for pid in "${all[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  local ns
  for ns in "${namespaces[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
}
trap cleanup EXIT
trap 'exit 130' INT TERM
[[ -z "$netns" ]] || setup_network

names=()  # names[k] is the process of pids[k]
start_agent() {  # ID: one agent, its log appended to (a restarted agent's goes on); pid in $!
  agent_command "$1"
  on_host "agent$1" "${argv[@]}" >>"$out/logs/agent_$1.log" 2>&1 &
}
start_agents() {
  local id
  for id in $robots; do
    : >"$out/logs/agent_$id.log"
    start_agent "$id"
    pids+=($!); names+=("react_agent/$id")
  done
}
# --kill-agent / --kill-manager: NAME AT [BACK] START..., in the foreground while the
# sim_bridge runs: SIGKILL the process NAME AT seconds on and, with BACK, run START... (which
# starts it again in the background) BACK seconds later.
inject_kill() {
  local name="$1" at="$2" back="$3" k
  shift 3
  sleep "$at"
  for k in "${!names[@]}"; do
    [[ "${names[$k]}" == "$name" ]] || continue
    printf 'run_simulation: %s fault injection: SIGKILL to %s\n' "$(date +%T.%3N)" "$name" >&2
    kill -KILL "${pids[$k]}" 2>/dev/null || true
    wait "${pids[$k]}" 2>/dev/null || true
    [[ -n "$back" ]] || { unset 'pids[k]' 'names[k]'; return; }
    sleep "$back"
    printf 'run_simulation: %s fault injection: %s started again\n' "$(date +%T.%3N)" "$name" >&2
    "$@"
    pids[$k]=$!
  done
}
start_manager() {  # its log appended to (a restarted manager's goes on); pid in $!
  manager_command
  on_host manager "${argv[@]}" >>"$out/logs/manager.log" 2>&1 &
}
start_first_manager() {  # a new run: no formation to resume
  rm -f "$out/manager.state"
  : >"$out/logs/manager.log"
  start_manager
  pids+=($!); names+=("react_manager")
}
bridge=(on_host sim "${bridge_command[@]}")
printf 'run_simulation: %s with robots %s%s (logs in %s/logs)\n' "$scenario" "$robots" \
  "${netns:+, one network namespace each on $netns.0/24}" "$out" >&2

if [[ -z "$agents_late" ]]; then
  start_agents
  start_first_manager
  "${bridge[@]}" 2>"$out/logs/sim_bridge.log" &
  bridge_pid=$!
else  # the reverse order, the agents last: the manager waits for them
  "${bridge[@]}" 2>"$out/logs/sim_bridge.log" &
  bridge_pid=$!
  start_first_manager
  sleep "$agents_late"
  start_agents
fi
# The faults' AT counts from here: the sim_bridge has started the run (false: it ended first).
run_started() {
  until grep -q '\] run started: ' "$out/logs/sim_bridge.log" 2>/dev/null; do
    kill -0 "$bridge_pid" 2>/dev/null || return 1
    sleep 0.05
  done
}
if [[ $faults -eq 1 ]] && ! run_started; then
  printf 'run_simulation: the run ended before it started: no fault injected\n' >&2
  faults=0
fi
if [[ $faults -eq 1 && -n "$kill_agent" ]]; then
  IFS=: read -r kill_id kill_at kill_back <<<"$kill_agent"
  inject_kill "react_agent/$kill_id" "$kill_at" "$kill_back" start_agent "$kill_id"
fi
if [[ $faults -eq 1 && -n "$kill_manager" ]]; then
  IFS=: read -r kill_at kill_back <<<"$kill_manager"
  inject_kill react_manager "$kill_at" "$kill_back" start_manager
fi
if [[ $faults -eq 1 && -n "$cut_agent" ]]; then
  IFS=: read -r cut_id cut_at cut_for <<<"$cut_agent"
  sleep "$cut_at"
  printf 'run_simulation: %s fault injection: react_agent/%s link down\n' "$(date +%T.%3N)" "$cut_id" >&2
  ip -n "$tag-agent$cut_id" link set eth0 down
  sleep "$cut_for"
  ip -n "$tag-agent$cut_id" link set eth0 up
  ip -n "$tag-agent$cut_id" route replace default dev eth0
  printf 'run_simulation: %s fault injection: react_agent/%s link up\n' "$(date +%T.%3N)" "$cut_id" >&2
fi
if [[ $faults -eq 1 && -n "$pause_bridge" ]]; then
  sleep "${pause_bridge%%:*}"
  printf 'run_simulation: %s fault injection: SIGSTOP to react_sim_bridge\n' "$(date +%T.%3N)" >&2
  kill -STOP "$bridge_pid"
  sleep "${pause_bridge##*:}"
  kill -CONT "$bridge_pid"
  printf 'run_simulation: %s fault injection: SIGCONT to react_sim_bridge\n' "$(date +%T.%3N)" >&2
fi
set +e
wait "$bridge_pid"
code=$?
bridge_pid=""  # reaped: its pid may belong to another process by the time cleanup runs
set -e

# Clean shutdown: SIGTERM, and every process must exit 0 on it within 5 s.
for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
unclean=0
for k in "${!pids[@]}"; do
  for _ in $(seq 50); do kill -0 "${pids[$k]}" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "${pids[$k]}" 2>/dev/null; then
    printf 'run_simulation: %s did not stop within 5 s of SIGTERM\n' "${names[$k]}" >&2
    unclean=1
    continue
  fi
  set +e
  wait "${pids[$k]}"
  child=$?
  set -e
  if [[ $child -ne 0 ]]; then
    printf 'run_simulation: %s exited with %d (see %s/logs)\n' "${names[$k]}" "$child" "$out" >&2
    unclean=1
  fi
done
if [[ $code -eq 0 && $unclean -ne 0 ]]; then code=3; fi
exit $code
