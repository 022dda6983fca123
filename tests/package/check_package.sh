#!/usr/bin/env bash
# check_package.sh install|lintian|units DEB: one check of the built package (tests/package).
# Unpacks DEB into a scratch root (removed on exit); every failure names what is wrong.
set -euo pipefail
check=$1 deb=$2
[ -f "$deb" ] || { echo "no package $deb (cmake --build build --target package)" >&2; exit 1; }
root=$(mktemp -d /tmp/hexapod-pkg-XXXXXX)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root/fs"
dpkg-deb -e "$deb" "$root/control"
fs=$root/fs
fail() { echo "FAIL: $*" >&2; exit 1; }

services="hexapod_sim encoder_io state_estimator controller actuator_io trajectory_planner recorder"
tools="hexapodctl hexapod-kin hexapod-design hexapod-log hexapod-run hexapod-bench"

case $check in
install)
  for s in $services; do
    [ -x "$fs/usr/libexec/hexapod/$s" ] || fail "service $s not in /usr/libexec/hexapod"
    [ -f "$fs/lib/systemd/system/hexapod-$s.service" ] || fail "no unit hexapod-$s.service"
    grep -qx "/etc/hexapod/services/$s.pbtxt" "$root/control/conffiles" ||
      fail "/etc/hexapod/services/$s.pbtxt is not a conffile"
    # The installed config, its relative paths (QoS profiles, geometry) resolved in /etc/hexapod.
    out=$("$fs/usr/libexec/hexapod/$s" --check-config --config "$fs/etc/hexapod/services/$s.pbtxt" 2>&1) ||
      fail "$s --check-config on the installed config: $out"
    echo "$out"
  done
  # The operator console: executable hexapod-console, config console.pbtxt, its unit, its page.
  [ -x "$fs/usr/libexec/hexapod/hexapod-console" ] || fail "hexapod-console not in /usr/libexec/hexapod"
  [ -f "$fs/lib/systemd/system/hexapod-console.service" ] || fail "no unit hexapod-console.service"
  grep -q "^ExecStart=/usr/libexec/hexapod/hexapod-console --config /etc/hexapod/services/console.pbtxt" \
    "$fs/lib/systemd/system/hexapod-console.service" || fail "hexapod-console.service: ExecStart"
  grep -q "hexapod-console.service" "$fs/lib/systemd/system/hexapod-dome.target" ||
    fail "hexapod-dome.target does not want hexapod-console.service"
  grep -qx "/etc/hexapod/services/console.pbtxt" "$root/control/conffiles" ||
    fail "/etc/hexapod/services/console.pbtxt is not a conffile"
  [ -f "$fs/usr/share/hexapod/console/www/index.html" ] || fail "no console page in /usr/share/hexapod/console/www"
  out=$("$fs/usr/libexec/hexapod/hexapod-console" --check-config \
    --config "$fs/etc/hexapod/services/console.pbtxt" 2>&1) ||
    fail "hexapod-console --check-config on the installed config: $out"
  echo "$out"
  # Under systemd no --domain is given: every service must be on the config's one domain.
  domains=$(cd "$fs/etc/hexapod/services" && grep -h '^ *domain_id:' $(printf '%s.pbtxt ' $services console) |
    awk '{print $2}' | sort -u)
  [ "$(wc -w <<<"$domains")" -eq 1 ] || fail "the installed configs' domain ids differ: $domains"
  for t in $tools; do
    [ -x "$fs/usr/bin/$t" ] || fail "tool $t not in /usr/bin"
    [ -f "$fs/usr/share/man/man1/$t.1.gz" ] || fail "no man page $t.1.gz"
  done
  for f in hexapod-tracker.target hexapod-dome.target hexapod-discovery.service; do
    [ -f "$fs/lib/systemd/system/$f" ] || fail "no unit $f"
  done
  grep -qx /etc/hexapod/discovery.env "$root/control/conffiles" || fail "discovery.env not a conffile"
  grep -qx /etc/hexapod/security.env "$root/control/conffiles" || fail "security.env not a conffile"
  # Secure is the deployed default: every service's unit passes security.env's arguments, and
  # the shipped file names the identity directory.
  grep -qx 'HEXAPOD_SECURITY_ARGS="--security /etc/hexapod/pki"' "$fs/etc/hexapod/security.env" ||
    fail "security.env does not make the services secure"
  for s in $services; do
    u="$fs/lib/systemd/system/hexapod-$s.service"
    grep -q '^EnvironmentFile=/etc/hexapod/security.env$' "$u" && grep -q '^ExecStart=.* \$HEXAPOD_SECURITY_ARGS$' "$u" ||
      fail "hexapod-$s.service does not pass the DDS-Security arguments"
  done
  [ -f "$fs/usr/share/doc/hexapod/copyright" ] || fail "no copyright file"
  # Nothing of the project's is linked dynamically (static libraries): no library to find.
  if ldd "$fs/usr/libexec/hexapod/controller" | grep -q "not found"; then
    fail "controller: $(ldd "$fs/usr/libexec/hexapod/controller" | grep 'not found')"
  fi
  # A broken installed config is refused before anything starts: exit 3, the field named.
  sed -i 's/^  domain_id: .*/  domain_id: 999/' "$fs/etc/hexapod/services/controller.pbtxt"
  rc=0
  out=$("$fs/usr/libexec/hexapod/controller" --check-config \
    --config "$fs/etc/hexapod/services/controller.pbtxt" 2>&1) || rc=$?
  [ "$rc" -eq 3 ] || fail "broken config: exit $rc, expected 3 ($out)"
  grep -q "common.domain_id" <<<"$out" || fail "broken config: the error does not name the field: $out"
  echo "broken config refused: $out"
  # hexapod-kin from /usr/bin: inverse kinematics of the paper's 100-mm hexapod at home
  # (every leg 0.1 m long; docs/kinematics.md).
  req='{"legs":{"base_joints":[[0.0662067,0.0618469,0],[0.0866643,0.0264133,0],[0.0204576,-0.0882601,0],[-0.0204576,-0.0882601,0],[-0.0866643,0.0264133,0],[-0.0662067,0.0618469,0]],"platform_joints":[[0.0143384,0.06186,0],[0.0607415,-0.0185126,0],[0.0464031,-0.0433474,0],[-0.0464031,-0.0433474,0],[-0.0607415,-0.0185126,0],[-0.0143384,0.06186,0]]},"home":{"position":[0,0,0.0854967],"quaternion":[1,0,0,0]},"pivot":[0,0,0],"pose":{"position":[0,0,0.0854967],"quaternion":[1,0,0,0]}}'
  out=$(echo "$req" | "$fs/usr/bin/hexapod-kin" ik)
  echo "hexapod-kin ik: $out"
  n=$(grep -o '0\.1000000[0-9]*' <<<"$out" | wc -l)
  [ "$n" -eq 6 ] || fail "hexapod-kin ik: expected six 0.1 m legs, got $out"
  ;;
lintian)
  command -v lintian >/dev/null || fail "lintian not installed (tools/setup)"
  rc=0
  out=$(lintian --tag-display-limit 0 "$deb" 2>&1) || rc=$?
  echo "${out:-lintian: no tags}"
  if grep -q '^E: ' <<<"$out"; then fail "lintian errors"; fi
  # Clean: no warning either (the role targets' WantedBy is overridden, with the reason, in
  # packaging/debian/lintian-overrides).
  if grep -q '^W: ' <<<"$out"; then fail "lintian warnings"; fi
  # lintian exits 1 on errors only (warnings give 0 with its default --fail-on error).
  [ "$rc" -eq 0 ] || fail "lintian exit $rc"
  ;;
units)
  # systemd-analyze verify needs every ExecStart executable: the unit copies point into the
  # scratch root. It exits 0 on unknown keys and bad values too: clean means no output.
  mkdir "$root/units"
  for u in "$fs"/lib/systemd/system/*; do
    sed -e "s|/usr/libexec/hexapod/|$fs/usr/libexec/hexapod/|g" \
        -e "s|/etc/hexapod/|$fs/etc/hexapod/|g" "$u" >"$root/units/$(basename "$u")"
  done
  ls "$root/units"
  # Documentation=man:hexapod-run(1) is checked too: the package's pages first, then the
  # system's (the trailing colon), for fast-discovery-server(1).
  verify() { MANPATH="$fs/usr/share/man:" systemd-analyze verify "$@" 2>&1; }
  rc=0
  out=$(verify "$root"/units/*) || rc=$?
  [ -z "$out" ] || { echo "$out"; fail "systemd-analyze verify: not clean"; }
  [ "$rc" -eq 0 ] || fail "systemd-analyze verify: exit $rc"
  echo "systemd-analyze verify: $(ls "$root/units" | wc -l) units clean"
  # The check can fail: a misspelt key in a copy is reported.
  sed 's/^RestartSec=/RestartSecs=/' "$root/units/hexapod-controller.service" \
    >"$root/units/hexapod-typo.service"
  out=$(verify "$root/units/hexapod-typo.service") || true
  grep -q "Unknown key 'RestartSecs'" <<<"$out" || fail "systemd-analyze missed a bad key: $out"
  ;;
*) echo "usage: check_package.sh install|lintian|units DEB" >&2; exit 2 ;;
esac
