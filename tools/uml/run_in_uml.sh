#!/usr/bin/env bash
# Runs a command where SocketCAN vcan interfaces exist: natively if this host's kernel has vcan,
# otherwise inside user-mode Linux (UML) with the host's root file system as its root.
#
#   tools/uml/run_in_uml.sh [options] [--] COMMAND [ARGS...]
#
# Options:
#   --vcan LIST     comma-separated vcan interfaces to create and bring up (default: vcan0)
#   --mode MODE     auto (default): native if vcan works here, else UML; native; uml
#                   (also from REACT_CAN_RUNNER)
#   --mem SIZE      UML memory (default: 512M; UML keeps it in a file under TMPDIR)
#   --timeout SECS  kill UML after this long (default: 1200); exit code 124 then
#   --kernel PATH   UML kernel (default: $UML_KERNEL, else linux.uml or linux on PATH)
#   -h, --help      this text
#
# The command runs as root in the current directory with this environment (and
# REACT_VCAN_INTERFACES set to LIST); its stdout and stderr are streamed to this script's stdout
# and stderr, and its exit status is this script's. Exit codes of the runner itself: 2 usage,
# 124 timeout, 125 UML could not be started or did not report an exit status.
#
# Natively, interfaces that do not exist are created (modprobe vcan, ip link add) and deleted
# afterwards; existing ones are only brought up. That needs root (CAP_NET_ADMIN).
#
# In UML: the kernel from Debian's user-mode-linux package boots with
# `rootfstype=hostfs rootflags=/ rw`, so the host's files (build tree, tools) are all there at
# the same paths. An init script written here mounts /proc, /sys and /dev/shm,
# inserts can, can-raw, can-dev and vcan from /usr/lib/uml/modules/<uml version>/ with insmod,
# creates the interfaces, runs the command, records its status in a file on the host and halts.
# Boot and halt take a few seconds. UML wants a writable TMPDIR (its memory file) and two at
# once gain nothing on a small machine: CTest gives its tests a RESOURCE_LOCK.
set -euo pipefail

usage() { sed -n '2,30p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { printf 'run_in_uml: %s\n' "$1" >&2; exit "${2:-125}"; }

vcan_list="vcan0"
mode="${REACT_CAN_RUNNER:-auto}"
mem="512M"
timeout_secs=1200
kernel="${UML_KERNEL:-}"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vcan) [[ $# -ge 2 ]] || die "--vcan needs a value" 2; vcan_list="$2"; shift 2 ;;
    --mode) [[ $# -ge 2 ]] || die "--mode needs a value" 2; mode="$2"; shift 2 ;;
    --mem) [[ $# -ge 2 ]] || die "--mem needs a value" 2; mem="$2"; shift 2 ;;
    --timeout) [[ $# -ge 2 ]] || die "--timeout needs a value" 2; timeout_secs="$2"; shift 2 ;;
    --kernel) [[ $# -ge 2 ]] || die "--kernel needs a value" 2; kernel="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    -*) die "unknown option $1 (see --help)" 2 ;;
    *) break ;;
  esac
done
[[ $# -gt 0 ]] || die "no command given (see --help)" 2
case "$mode" in auto|native|uml) ;; *) die "--mode must be auto, native or uml, not '$mode'" 2 ;; esac
[[ "$timeout_secs" =~ ^[0-9]+$ ]] || die "--timeout must be a number of seconds" 2
IFS=',' read -r -a interfaces <<< "$vcan_list"
for name in "${interfaces[@]}"; do
  [[ "$name" =~ ^[A-Za-z0-9_.-]{1,15}$ ]] || die "bad interface name '$name'" 2
done
export REACT_VCAN_INTERFACES="$vcan_list"

# --- native ----------------------------------------------------------------------------------

created=()
delete_created() {
  local name
  for name in "${created[@]}"; do ip link del dev "$name" 2>/dev/null || true; done
}

# Creates the missing interfaces and brings all of them up; false (and undoes its work) if this
# host cannot, e.g. no vcan module or no CAP_NET_ADMIN.
native_setup() {
  command -v ip >/dev/null || return 1
  modprobe -q can_raw 2>/dev/null || true
  modprobe -q vcan 2>/dev/null || true
  local name
  for name in "${interfaces[@]}"; do
    if [[ -e "/sys/class/net/$name" ]]; then
      # ARPHRD_CAN = 280: an existing interface of another type is a configuration error.
      [[ "$(cat "/sys/class/net/$name/type")" == 280 ]] || { delete_created; return 1; }
    elif ip link add dev "$name" type vcan 2>/dev/null; then
      created+=("$name")
    else
      delete_created; return 1
    fi
    ip link set dev "$name" up 2>/dev/null || { delete_created; return 1; }
  done
  # vcan without can-raw is no use to a raw socket.
  [[ -d /proc/net/can ]] || { delete_created; return 1; }
}

if [[ "$mode" != uml ]]; then
  if native_setup; then
    trap delete_created EXIT
    status=0
    "$@" || status=$?
    exit "$status"
  fi
  [[ "$mode" == native ]] && die "no native vcan here (needs the vcan and can-raw modules and root)"
fi

# --- user-mode Linux -------------------------------------------------------------------------

if [[ -z "$kernel" ]]; then
  kernel="$(command -v linux.uml || command -v linux || true)"
fi
[[ -n "$kernel" && -x "$kernel" ]] || die "no UML kernel: install user-mode-linux (./react setup)"
# The modules must match the kernel: take the newest tree (Debian ships one).
modules_root="/usr/lib/uml/modules"
uml_version="$(ls -1 "$modules_root" 2>/dev/null | sort -V | tail -n 1 || true)"
[[ -n "$uml_version" ]] || die "no UML modules under $modules_root: install user-mode-linux"
modules="$modules_root/$uml_version/kernel"
for module in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko \
              drivers/net/can/vcan.ko; do
  [[ -f "$modules/$module" ]] || die "missing UML module $modules/$module"
done
command -v insmod >/dev/null || die "insmod not found: install kmod (./react setup)"

# Scratch directory on the host; UML sees it at the same path through hostfs.
base="${TMPDIR:-/tmp}"
[[ -d "$base" && -w "$base" ]] || base=/tmp
work="$(mktemp -d "$base/react-uml.XXXXXX")"
cleanup() { rm -rf "$work"; }
trap cleanup EXIT

# The environment, as bash can read it back (declare -x lines); minus what describes this shell.
export -p | grep -Ev '^declare -x (BASHOPTS|BASH_VERSINFO|EUID|PPID|SHELLOPTS|UID|SHLVL|PWD|OLDPWD|_)=' \
  > "$work/env.sh" || true
{
  printf 'cd %q\n' "$PWD"
  printf 'exec'
  printf ' %q' "$@"
  printf '\n'
} > "$work/command.sh"

{
  printf 'modules=%q\n' "$modules"
  printf 'interfaces=(%s)\n' "${interfaces[*]}"
} > "$work/params.sh"

# PID 1 of the guest. It must never simply exit (the kernel would panic): it ends in finish().
cat > "$work/init.sh" <<'EOF'
#!/bin/bash
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
work="$(dirname "$0")"
source "$work/params.sh"
finish() {
  sync
  # halt -f stops the UML kernel at once; the sysrq fallback needs no tool at all.
  halt -f 2>/dev/null || poweroff -f 2>/dev/null || echo o > /proc/sysrq-trigger
  while true; do sleep 60; done
}
setup() {
  mount -t proc proc /proc || return 1
  mount -t sysfs sysfs /sys || return 1
  mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm || return 1
  ip link set lo up
  local m name
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko \
           drivers/net/can/vcan.ko; do
    insmod "$modules/$m" || { echo "insmod $m failed"; return 1; }
  done
  for name in "${interfaces[@]}"; do
    ip link add dev "$name" type vcan && ip link set dev "$name" up \
      || { echo "cannot create $name"; return 1; }
  done
}
if ! setup > "$work/setup.log" 2>&1; then
  echo setup > "$work/status"
  finish
fi
status=0
(
  set +e
  source "$work/env.sh"
  source "$work/command.sh"
) > "$work/stdout" 2> "$work/stderr" < /dev/null || status=$?
echo "$status" > "$work/status"
finish
EOF
chmod +x "$work/init.sh"
: > "$work/stdout"
: > "$work/stderr"

# UML keeps guest memory in a file under TMPDIR: give it the (writable) scratch directory.
start_ns=$(date +%s%N)
TMPDIR="$work" timeout --kill-after=10 "$timeout_secs" "$kernel" \
  mem="$mem" rootfstype=hostfs rootflags=/ rw init="$work/init.sh" \
  con=null con0=null,fd:2 quiet < /dev/null > "$work/console" 2>&1 &
uml_pid=$!
# Stream the command's output while it runs (as far as the guest has written it back); tail
# ends when UML does.
tail -q -s 0.2 -n +1 --pid="$uml_pid" -f "$work/stdout" &
tail_out=$!
tail -q -s 0.2 -n +1 --pid="$uml_pid" -f "$work/stderr" >&2 &
tail_err=$!
uml_status=0
wait "$uml_pid" || uml_status=$?
wait "$tail_out" "$tail_err" 2>/dev/null || true
elapsed_ms=$(( ($(date +%s%N) - start_ns) / 1000000 ))

if [[ "$uml_status" -eq 124 || "$uml_status" -eq 137 ]]; then
  die "UML timed out after ${timeout_secs}s" 124
fi
if [[ ! -f "$work/status" ]]; then
  cat "$work/console" >&2 || true
  cat "$work/setup.log" >&2 2>/dev/null || true
  die "UML exited ($uml_status) without reporting the command's status"
fi
status="$(cat "$work/status")"
if [[ "$status" == setup ]]; then
  cat "$work/setup.log" >&2
  die "setting up CAN inside UML failed"
fi
printf 'run_in_uml: %s ran in UML %s (%d.%03d s including boot and halt), exit status %s\n' \
  "$1" "$uml_version" $((elapsed_ms / 1000)) $((elapsed_ms % 1000)) "$status" >&2
exit "$status"
