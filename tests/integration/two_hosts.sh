#!/bin/bash
# Two hosts in two network namespaces joined by a veth pair (addresses exist only inside them):
#   tracker (hxp-a-PID, 10.77.0.1): fast-discovery-server, hexapod_sim, actuator_io, controller,
#                                    state_estimator, encoder_io
#   dome    (hxp-b-PID, 10.77.0.2): trajectory_planner and the checking participant
#                                    (two_hosts_dome)
# Every process uses deploy/qos/two_hosts.xml (UDP only, discovery through the server on the
# tracker address, no multicast); the addresses are the ones that file names. The
# namespaces are deleted and every process this script started is stopped (by PID) on every
# exit path. Exit 77 (ctest SKIP_RETURN_CODE) when not root or `ip netns` is unavailable.
# Usage: two_hosts.sh BIN_DIR DEPLOY_DIR DOME_EXE [DOMAIN]
set -u
BIN=$1 DEPLOY=$2 DOME=$3 DOMAIN=${4:-171}
SKIP=77
PROFILE=$DEPLOY/qos/two_hosts.xml
TRACKER_IP=10.77.0.1 DOME_IP=10.77.0.2   # as in two_hosts.xml
A=hxp-a-$$ B=hxp-b-$$ VA=hxpa$$ VB=hxpb$$
LOG=${TMPDIR:-/tmp}/hexapod-it-two-hosts-$$
mkdir -p "$LOG"

[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns"; exit $SKIP; }
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit $SKIP; }
for f in "$BIN"/{hexapod_sim,actuator_io,controller,state_estimator,encoder_io,trajectory_planner} "$DOME" \
         /usr/bin/fast-discovery-server "$PROFILE"; do
  [ -e "$f" ] || { echo "FAIL: $f missing"; exit 1; }
done

pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 30); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  ip netns del "$A" 2>/dev/null
  ip netns del "$B" 2>/dev/null
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

if ! ip netns add "$A" 2>"$LOG/netns.err"; then
  echo "SKIP: ip netns unavailable: $(cat "$LOG/netns.err")"; exit $SKIP
fi
ip netns add "$B" || exit 1
ip -n "$A" link add "$VA" type veth peer name "$VB" netns "$B" || exit 1
ip -n "$A" addr add $TRACKER_IP/24 dev "$VA" && ip -n "$A" link set "$VA" up && ip -n "$A" link set lo up || exit 1
ip -n "$B" addr add $DOME_IP/24 dev "$VB" && ip -n "$B" link set "$VB" up && ip -n "$B" link set lo up || exit 1

declare -A pid_of
start() {  # start NS NAME CMD...   (ip netns exec execs the command: $! is its PID)
  local ns=$1 name=$2; shift 2
  ip netns exec "$ns" "$@" >"$LOG/$name.out" 2>&1 &
  pids+=($!)
  pid_of[$name]=$!
}
service() {  # service NS NAME [EXTRA ARGS]
  local ns=$1 name=$2; shift 2
  start "$ns" "$name" "$BIN/$name" --config "$DEPLOY/services/$name.pbtxt" --domain "$DOMAIN" --profile "$PROFILE" \
    --clock realtime --log-dir "$LOG" --log-level info "$@"
}
# The discovery server runs at normal priority: started under `chrt -f 10` it came up ("Server
# is running") but matched nobody across the namespaces in 4 of 4 runs on a quiet machine (the
# same binaries passed at once without chrt), so SCHED_FIFO is not used for it.
start "$A" discovery-server /usr/bin/fast-discovery-server -i 0 -l $TRACKER_IP -p 11811
sleep 0.5
for s in hexapod_sim actuator_io controller state_estimator encoder_io; do service "$A" $s; done
# The planner's file says normal scheduling (the tracker's FIFO budget); here it shares the 2
# cores with the tracker side and whatever else builds, and at normal priority its setpoints go
# stale (> 50 ms) under load: FIFO 10 on the "dome host", below the loop.
service "$B" trajectory_planner --rt-priority 10

echo "two hosts: tracker $A ($TRACKER_IP), dome $B ($DOME_IP), domain $DOMAIN, logs $LOG"
ip netns exec "$B" timeout --kill-after=5 150 "$DOME" --domain "$DOMAIN" --profile "$PROFILE" &
dome=$!
pids+=($dome)
wait $dome
rc=$?
# A service that died on its own is a failure too.
for s in discovery-server hexapod_sim actuator_io controller state_estimator encoder_io trajectory_planner; do
  if ! kill -0 "${pid_of[$s]}" 2>/dev/null; then
    echo "FAIL: $s exited early:"; tail -5 "$LOG/$s.out"; rc=1
  fi
done
[ $rc = 0 ] && echo "PASS: the loop closes across the two hosts" || echo "FAIL (rc $rc): logs in $LOG"
exit $rc
