#!/bin/bash
# The two-host site (deploy/site/example.pbtxt) in two network namespaces joined by a veth pair,
# each host started as it would be on its computer:
#   tracker ns: hexapod-run --site SITE --host tracker   (its discovery server + the loop)
#   dome ns:    hexapod-run --site SITE --host dome      (its discovery server, planner, recorder)
# then two_hosts_check in the dome namespace (what it checks: the comment at its top). The
# addresses and interface names are read from the site file, the only place they are written.
# The namespaces, the veth pair and every process this script started are removed (by PID) on
# every exit path. Exit 77 (ctest SKIP_RETURN_CODE) when not root or without `ip netns`.
# Usage: two_hosts_site.sh BIN_DIR SITE CHECK_EXE DOMAIN [SECONDS]
# Lockstep by default (TWO_HOSTS_CLOCK=realtime for the real-time loop, as hexapod-bench
# two-hosts runs it): what the test asserts must not depend on how busy the machine is.
# TWO_HOSTS_SECURE=1 (hexapod-bench two-hosts --secure): the same site made secure, identities
# from tools/hexapod-pki in the log directory, a copy of the site with `security { mode:
# "secure" pki_dir: ... }` (no discovery server runs: docs/deployment.md), the check as operator
# and its hexapodctl as tcs.
set -u
BIN=$(realpath "$1") SITE=$(realpath "$2") CHECK=$(realpath "$3") DOMAIN=$4 SECONDS_=${5:-3}
CLOCK=${TWO_HOSTS_CLOCK:-lockstep}
SECURE=${TWO_HOSTS_SECURE:-0}
SKIP=77
T=hxs-t-$$ D=hxs-d-$$
LOG=${TWO_HOSTS_LOG:-${TMPDIR:-/tmp}/hexapod-it-two-hosts-site-$$}
mkdir -p "$LOG"

[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns"; exit $SKIP; }
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit $SKIP; }
command -v iptables >/dev/null || { echo "SKIP: no iptables"; exit $SKIP; }
for f in "$BIN"/{hexapod-run,hexapodctl,hexapod_sim,actuator_io,controller,state_estimator,encoder_io,trajectory_planner,recorder} \
         "$CHECK" /usr/bin/fast-discovery-server "$SITE"; do
  [ -e "$f" ] || { echo "FAIL: $f missing"; exit 1; }
done

# host_field HOST FIELD: the field of that host's block in the site file (text format, one
# `field: "value"` per line as the bundled sites are written).
host_field() {
  awk -v h="$1" -v f="$2" '
    /^hosts *\{/ { inb = 1; name = ""; val = ""; next }
    inb && $1 == "name:" { gsub(/"/, "", $2); name = $2 }
    inb && $1 == f ":" { gsub(/"/, "", $2); val = $2 }
    inb && /^\}/ { if (name == h) { print val; exit } inb = 0 }' "$SITE"
}
T_IP=$(host_field tracker address) T_IF=$(host_field tracker interface)
D_IP=$(host_field dome address) D_IF=$(host_field dome interface)
[ -n "$T_IP" ] && [ -n "$T_IF" ] && [ -n "$D_IP" ] && [ -n "$D_IF" ] ||
  { echo "FAIL: cannot read the hosts tracker and dome from $SITE"; exit 1; }

SECURITY_ARGS=()
if [ "$SECURE" = 1 ]; then
  PKI_TOOL=$(realpath "$(dirname "$0")/../../tools/hexapod-pki")
  PKI=$LOG/pki
  rm -rf "$PKI"
  { "$PKI_TOOL" init "$PKI" &&
    for n in hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner \
             recorder tcs operator; do "$PKI_TOOL" issue "$PKI" "$n" || exit 1; done &&
    "$PKI_TOOL" sign "$PKI"; } >"$LOG/pki.out" 2>&1 || { echo "FAIL: hexapod-pki (see $LOG/pki.out)"; exit 1; }
  # Both "computers" read the one directory (on a real site each holds its own part).
  cp "$SITE" "$LOG/site_secure.pbtxt"
  printf '\nsecurity { mode: "secure" pki_dir: "%s" }\n' "$PKI" >>"$LOG/site_secure.pbtxt"
  SITE=$LOG/site_secure.pbtxt
  SECURITY_ARGS=(--security "$PKI")
fi

pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 60); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  ip netns del "$T" 2>/dev/null
  ip netns del "$D" 2>/dev/null
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

if ! ip netns add "$T" 2>"$LOG/netns.err"; then
  echo "SKIP: ip netns unavailable: $(cat "$LOG/netns.err")"; exit $SKIP
fi
ip netns add "$D" || exit 1
ip -n "$T" link add "$T_IF" type veth peer name "$D_IF" netns "$D" || exit 1
ip -n "$T" addr add "$T_IP/24" dev "$T_IF" && ip -n "$T" link set "$T_IF" up && ip -n "$T" link set lo up || exit 1
ip -n "$D" addr add "$D_IP/24" dev "$D_IF" && ip -n "$D" link set "$D_IF" up && ip -n "$D" link set lo up || exit 1
# Both ends RUNNING before anything starts (docs/architecture.md, "Two hosts": Fast
# DDS announces loopback only when the link is not RUNNING yet; querying the link applies the
# kernel's pending carrier event). hexapod-run waits for its interface too.
for _ in $(seq 100); do
  ip -n "$T" -o link show "$T_IF" | grep -q 'state UP' && ip -n "$D" -o link show "$D_IF" | grep -q 'state UP' && break
  sleep 0.05
done

host() {  # host NS NAME [EXTRA]: hexapod-run --site for that host, run dir $LOG/NAME
  local ns=$1 name=$2; shift 2
  mkdir -p "$LOG/$name"
  (cd "$LOG/$name" && exec ip netns exec "$ns" "$BIN/hexapod-run" --site "$SITE" --host "$name" \
      --domain "$DOMAIN" --clock "$CLOCK" --no-cpu-plan --log-dir "$LOG/$name" "$@") \
      >"$LOG/$name.out" 2>&1 &
  pids+=($!)
}
host "$T" tracker
# The planner above the loop services and below the controller (SCHED_FIFO 25): on a site it
# has the dome's computer to itself; here both "hosts" share 2 cores, and at its deployed 10
# (below the loop's 20) the setpoint hop's p99 was 580-660 us against 180-380 us at 25, with
# no difference in the loop's in-time fraction (docs/benchmarks.md, "Two hosts").
# TWO_HOSTS_PLANNER_RT=N overrides it.
host "$D" dome --rt-priority "trajectory_planner=${TWO_HOSTS_PLANNER_RT:-25}"

echo "two-host site: tracker $T ($T_IP $T_IF), dome $D ($D_IP $D_IF), domain $DOMAIN, $CLOCK clock, $([ "$SECURE" = 1 ] && echo "DDS-Security" || echo "plain DDS"), logs $LOG"
for _ in $(seq 100); do
  [ -s "$LOG/tracker/profiles_tracker.xml" ] && [ -s "$LOG/dome/profiles_dome.xml" ] && break
  sleep 0.1
done
ip netns exec "$D" timeout --kill-after=5 150 "$CHECK" --domain "$DOMAIN" \
  --profile "$LOG/dome/profiles_dome.xml" --tracker-ns "$T" --tracker-run "$LOG/tracker" \
  --tracker-profile "$LOG/tracker/profiles_tracker.xml" --hexapodctl "$BIN/hexapodctl" \
  --seconds "$SECONDS_" "${SECURITY_ARGS[@]}" &
check=$!
pids+=($check)
wait $check
rc=$?
for h in tracker dome; do
  grep -q "exited with code" "$LOG/$h/hexapod-run.log" 2>/dev/null &&
    { echo "$h: restarts (the check kills the controller once):"; grep "exited with code" "$LOG/$h/hexapod-run.log" | tail -5; }
done
[ $rc = 0 ] && echo "PASS: the two-host site" || echo "FAIL (rc $rc): logs in $LOG"
exit $rc
