#!/usr/bin/env bash
# ctest bench_security (label security): a short `hexapod-bench security` (domain 98, ~40 s)
# and issue 15's goals that do not depend on timing: every stranger and spoof figure 0,
# engineering reads (> 0) and commands nothing, the TCS commands (> 0), both start-ups refused,
# both loops measured. The latency ratio and the in-time fractions are figures of the bench,
# not asserted here (docs/security.md).
set -euo pipefail
bench=$1 dir=$2
mkdir -p "$dir"
"$bench" security --seconds 3s --warmup 1s --probe 2s --domain 98 --no-cpu-plan \
  --log-dir "$dir" >"$dir/bench.out" 2>"$dir/bench.err" || {
  echo "hexapod-bench security failed (exit $?):"; tail -20 "$dir/bench.err"; cat "$dir/bench.out"; exit 1; }
cat "$dir/bench.out"
tail -1 "$dir/bench.out" | /usr/bin/python3 -c '
import json, sys
j = json.loads(sys.stdin.read())
keys = ["stranger_samples_read", "stranger_commands_accepted", "stranger_setpoints_applied",
        "stranger_actuator_commands_applied", "spoofed_health_accepted", "engineering_samples_read",
        "engineering_commands_accepted", "tcs_commands_accepted", "tampered_permissions_refused",
        "expired_certificate_refused", "loop_latency_us_p50_plain", "loop_latency_us_p50_secure",
        "loop_latency_us_p99_plain", "loop_latency_us_p99_secure", "secure_in_time_fraction"]
bad = []
if list(j.keys()) != keys: bad.append("keys differ from issue 15: %s" % list(j.keys()))
for k in keys[:5] + ["engineering_commands_accepted"]:
    if j.get(k) != 0: bad.append("%s = %s, want 0" % (k, j.get(k)))
for k in ["engineering_samples_read", "tcs_commands_accepted"]:
    if not j.get(k, 0) > 0: bad.append("%s = %s, want > 0" % (k, j.get(k)))
for k in ["tampered_permissions_refused", "expired_certificate_refused"]:
    if j.get(k) is not True: bad.append("%s = %s, want true" % (k, j.get(k)))
for k in keys[10:14]:
    if not (isinstance(j.get(k), (int, float)) and j[k] > 0): bad.append("%s = %s: no loop measured" % (k, j.get(k)))
if bad:
    print("\n".join(bad)); sys.exit(1)
print("bench_security: every goal of issue 15 that does not depend on timing holds")
'
