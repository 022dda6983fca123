#!/bin/bash
# Two hosts in two network namespaces joined by a veth pair (addresses exist only inside them):
#   tracker (hxp-a-PID, 10.77.0.1): fast-discovery-server, hexapod_sim, actuator_io, controller,
#                                    state_estimator, encoder_io
#   dome    (hxp-b-PID, 10.77.0.2): trajectory_planner and the checking participant
#                                    (two_hosts_dome)
# Every process uses deploy/qos/two_hosts.xml (UDP only, discovery through the server on the
# tracker address, no multicast); the addresses are the ones that file names. Nothing starts
# before both veth ends are RUNNING (see the comment at the wait: that was the cause of the
# discovery failures). TWO_HOSTS_PCAP=1 also captures the UDP traffic of both namespaces. The
# namespaces are deleted and every process this script started is stopped (by PID) on every
# exit path. Exit 77 (ctest SKIP_RETURN_CODE) when not root or `ip netns` is unavailable.
# Usage: [TWO_HOSTS_CLOCK=realtime] two_hosts.sh BIN_DIR DEPLOY_DIR DOME_EXE [DOMAIN]
# Lockstep by default: what this test asserts (discovery across the link, the loop closes and
# settles) must not depend on how busy the machine is; the real-time loop is measured by
# hexapod-bench realtime. TWO_HOSTS_CLOCK=realtime runs it in real time, as it ran before.
set -u
BIN=$1 DEPLOY=$2 DOME=$3 DOMAIN=${4:-171}
CLOCK=${TWO_HOSTS_CLOCK:-lockstep}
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

# No participant may start before both veth ends are RUNNING (operstate UP). This was the cause of
# the runs where the dome never discovered anybody (6 of 7 on 2026-12-14). Fast DDS 2.9 lists the
# interfaces once, when it creates a participant. It skips those without IFF_RUNNING
# (IPFinder::getIPs), and when only loopback is left it announces 127.0.0.1 as its
# metatraffic/default unicast locators for the participant's whole life. The veth end brought up
# first (tracker) is RUNNING at once. The end brought up second (dome) stays "UP, not RUNNING"
# for ~0.7-1.0 s on this kernel (6.18; measured 3/3): the kernel applies that carrier-on event only
# on its next linkwatch run, and linkwatch runs at most once a second. The dome's planner and
# checker started inside that window: their DATA(p) said 127.0.0.1:50160/50162 (tcpdump in the
# namespaces). The discovery server sent its answers and the tracker services' DATA(p) to
# 127.0.0.1 in the tracker namespace, where those ports belong to state_estimator and
# hexapod_sim, so the dome heard nothing for the whole run. Timing decided pass or fail. A SIMPLE
# discovery profile would fail the same way (same locators). Querying the link (`ip link show`,
# also this loop) applies the pending event at once; that is why runs with extra `ip`/tcpdump
# steps at start-up passed. On real hosts the same rule holds: start the services once the
# interface is up and running (systemd: After=/Wants=network-online.target).
link_running() {  # link_running NS DEV
  ip -n "$1" -o link show "$2" 2>/dev/null | grep -q 'state UP'
}
for _ in $(seq 100); do
  link_running "$A" "$VA" && link_running "$B" "$VB" && break
  sleep 0.05
done
if ! link_running "$A" "$VA" || ! link_running "$B" "$VB"; then
  echo "FAIL: the veth pair is not running after 5 s:"; ip -n "$A" -o link show "$VA"; ip -n "$B" -o link show "$VB"; exit 1
fi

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
    --clock "$CLOCK" --log-dir "$LOG" --log-level info --cpus any "$@"
}
# --cpus any: whatever CPU plan the deploy configs carry (none deployed), this test shares the
# machine with the other ctest jobs and keeps the placement it was stabilised with.
# TWO_HOSTS_PCAP=1: capture the UDP traffic in both namespaces into $LOG/{tracker,dome}.pcap.
# Leaves out the loopback user data (odd ports), which is the 1 kHz loop and not discovery.
if [ "${TWO_HOSTS_PCAP:-0}" = 1 ] && command -v tcpdump >/dev/null; then
  for ns in "$A" "$B"; do
    [ "$ns" = "$A" ] && side=tracker || side=dome
    start "$ns" tcpdump-$side tcpdump -i any -n -U -s 0 -w "$LOG/$side.pcap" "udp and not (dst host 127.0.0.1 and udp[2:2] & 1 = 1)"
  done
  for _ in $(seq 100); do
    grep -q listening "$LOG/tcpdump-tracker.out" && grep -q listening "$LOG/tcpdump-dome.out" && break
    sleep 0.02
  done
fi
# The discovery server runs at normal priority. Its 4 failures of 4 under `chrt -f 10` were the
# not-RUNNING dome interface above, not the priority: with the wait in place it passed 2 of 2
# under chrt at load ~15. It needs no real-time priority, so it gets none.
start "$A" discovery-server /usr/bin/fast-discovery-server -i 0 -l $TRACKER_IP -p 11811
sleep 0.5
for s in hexapod_sim actuator_io controller state_estimator encoder_io; do service "$A" $s; done
# The planner's file says normal scheduling (the tracker's FIFO budget). On a real dome computer
# it would have the CPU to itself. Here it shares the 2 cores with the tracker loop (FIFO 20, the
# controller 30) and with whatever else runs, often another loop at the same priorities. At
# normal priority its setpoints go stale (> 50 ms) under load. At FIFO 10 the loop threads
# above it could still starve it for 50 ms: the controller latched StaleSetpoint in 1 of 3
# runs at load ~5, on every retry. So it runs at FIFO 25, above the loop services and below
# the controller (4 of 4 at load 5-10).
service "$B" trajectory_planner --rt-priority 25

echo "two hosts: tracker $A ($TRACKER_IP), dome $B ($DOME_IP), domain $DOMAIN, $CLOCK clock, logs $LOG"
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
