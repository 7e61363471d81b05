#!/usr/bin/env bash
# Creates the DDS Security credentials of an MRNAV team (docs/security.md): a team CA (identity
# and permissions CA), one ECDSA P-256 identity certificate per process (world, recorder,
# robot_<id>.<module>), the governance document and each identity's permissions, signed with
# openssl (S/MIME, as Fast DDS's builtin Access-Permissions plugin reads them).
#
#   deploy/security/make-team.sh --out DIR --robots N [--modules M,M] [--days D] [--domains LO-HI]
#   deploy/security/make-team.sh --out DIR --rotate IDENTITY [--days D]
#
# DIR/ca/ holds the CA key: keep it off the robots. DIR/<identity>/ is everything one process
# needs (identity_ca.pem, permissions_ca.pem, governance.p7s, cert.pem, key.pem, permissions.p7s,
# plus the unsigned XML for reading); a process is pointed at DIR with --security.
# --rotate issues a new key and certificate (same subject, so the permissions stay valid) and
# re-signs the identity's permissions with a new validity; the process must be restarted.
# Exit codes: 0 done, 2 bad arguments, 1 openssl failed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
security_py="$here/../lib/security.py"
out=""
robots=""
modules="medium_horizon_planner"
days=365
domains="0-232"
rotate=""
usage() { sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:-}"; shift 2 ;;
    --robots) robots="${2:-}"; shift 2 ;;
    --modules) modules="${2:-}"; shift 2 ;;
    --days) days="${2:-}"; shift 2 ;;
    --domains) domains="${2:-}"; shift 2 ;;
    --rotate) rotate="${2:-}"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "make-team.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[ -n "$out" ] || { echo "make-team.sh: --out is required" >&2; exit 2; }
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make-team.sh: --days '$days': expected a positive integer" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make-team.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }

org="MRNAV"
not_before="$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"

quiet() { # runs openssl quietly, printing its output only when it fails
  local log
  log="$(mktemp)"
  if ! "$@" > "$log" 2>&1; then
    echo "make-team.sh: failed: $*" >&2
    cat "$log" >&2
    rm -f "$log"
    exit 1
  fi
  rm -f "$log"
}

sign() { # sign IN OUT: S/MIME text signature by the team CA
  quiet openssl smime -sign -in "$1" -text -out "$2" -signer "$out/ca/ca.pem" -inkey "$out/ca/ca.key"
}

issue() { # issue IDENTITY: key, certificate and signed permissions (DIR/IDENTITY/permissions.xml)
  local id="$1" dir="$out/$1"
  quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem.new"
  quiet openssl req -new -key "$dir/key.pem.new" -subj "/O=$org/CN=$id" -out "$dir/cert.csr"
  quiet openssl x509 -req -in "$dir/cert.csr" -CA "$out/ca/ca.pem" -CAkey "$out/ca/ca.key" \
    -set_serial "0x$(openssl rand -hex 16)" -days "$days" -sha256 -out "$dir/cert.pem.new"
  rm -f "$dir/cert.csr"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  mv "$dir/key.pem.new" "$dir/key.pem"
  mv "$dir/cert.pem.new" "$dir/cert.pem"
  chmod 600 "$dir/key.pem"
  cp "$out/ca/ca.pem" "$dir/identity_ca.pem"
  cp "$out/ca/ca.pem" "$dir/permissions_ca.pem"
  cp "$out/governance.p7s" "$dir/governance.p7s"
}

if [ -n "$rotate" ]; then
  [ -f "$out/ca/ca.key" ] || { echo "make-team.sh: --rotate: no team CA in $out/ca" >&2; exit 2; }
  [ -d "$out/$rotate" ] || { echo "make-team.sh: --rotate: no identity '$rotate' in $out" >&2; exit 2; }
  old_serial="$(openssl x509 -in "$out/$rotate/cert.pem" -noout -serial)"
  python3 "$security_py" permissions "$rotate" "CN=$rotate,O=$org" "$not_before" "$not_after" \
    --domains "$domains" > "$out/$rotate/permissions.xml" || exit 2
  issue "$rotate"
  echo "make-team.sh: $rotate: $old_serial replaced by $(openssl x509 -in "$out/$rotate/cert.pem" -noout -serial)" >&2
  exit 0
fi

[[ "$robots" =~ ^[0-9]+$ ]] || { echo "make-team.sh: --robots '$robots': expected a robot count" >&2; exit 2; }
mkdir -p "$out/ca"
chmod 700 "$out/ca"
quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/ca/ca.key"
quiet openssl req -x509 -new -key "$out/ca/ca.key" -sha256 -days "$days" \
  -subj "/O=$org/CN=$org team CA" -out "$out/ca/ca.pem"
identities="$(python3 "$security_py" documents --out "$out" --robots "$robots" --modules "$modules" \
  --org "$org" "$not_before" "$not_after" --domains "$domains")" || exit 2
sign "$out/governance.xml" "$out/governance.p7s"
count=0
while read -r id; do
  issue "$id"
  count=$((count + 1))
done <<< "$identities"
echo "make-team.sh: $count identities in $out (CA $(openssl x509 -in "$out/ca/ca.pem" -noout -fingerprint -sha256 | cut -d= -f2 | cut -c1-23)...)" >&2
