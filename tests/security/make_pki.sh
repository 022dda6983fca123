#!/usr/bin/env bash
# The security tests' PKI, made once per ctest run by tools/hexapod-pki (fixture security_pki):
#   DIR/site     every identity the tests use, signed; then actuator_io revoked (CRL, grant
#                dropped), hexapod_sim issued already expired (back-dated, 1 day), and
#                state_estimator issued after the last signing (a valid certificate, no grant)
#   DIR/foreign  another site's CA with a tcs identity (the wrong CA)
set -euo pipefail
pki=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
"$pki" init "$dir/site" >/dev/null
for n in trajectory_planner controller operator tcs engineering injector recorder encoder_io actuator_io; do
  "$pki" issue "$dir/site" "$n" >/dev/null
done
"$pki" issue "$dir/site" hexapod_sim --start 20200101000000Z --days 1 >/dev/null
"$pki" sign "$dir/site" >/dev/null
"$pki" revoke "$dir/site" actuator_io >/dev/null
"$pki" issue "$dir/site" state_estimator >/dev/null
"$pki" init "$dir/foreign" --org "another site" >/dev/null
"$pki" issue "$dir/foreign" tcs >/dev/null
"$pki" sign "$dir/foreign" >/dev/null
echo "security test PKI in $dir"
