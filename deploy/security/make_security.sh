#!/usr/bin/env bash
# Makes the DDS Security files of a REACT fleet with openssl (Fast DDS's built-in plugins:
# PKI-DH authentication, Access-Permissions, AES-GCM-GMAC cryptography):
#   DIR/ca.pem, ca.key       the fleet's CA, which signs every identity and every document
#   DIR/governance.p7s       the domain's rules: no unauthenticated participant, every topic's
#                            data encrypted (AES-GCM), discovery encrypted, access control on
#   DIR/NAME/cert.pem        the identity of each participant (its certificate, CN=NAME) and
#   DIR/NAME/key.pem         its private key
#   DIR/NAME/permissions.p7s what it may publish and read (every identity reads every react
#                            topic; the writers are the topics' owners, docs/messages.md):
#       manager     react/formation
#       agentN      react/trajectory and react/agent_status, for each robot id N
#       sim_bridge  react/robot_state, react/scan, react/obstacles, react/map
#       inspect     nothing (react_inspect only reads)
# The identity a process uses is its participant name without "react_" and "/"
# (react_agent/3: agent3). Enable security with react.yaml's dds.security: DIR.
#
#   deploy/security/make_security.sh --robots "1 2 3 4 5 6 7" --out DIR [--days N]
#   deploy/security/make_security.sh --robots "1 2" --out DIR --identity guest:react/formation
#
# --identity NAME[:TOPIC,...] adds an identity that may publish the TOPICs (e.g. for a tool).
# --days: how long the certificates and permissions are valid (default 3650). The CA key stays
# in DIR/ca.key: keep it off the robots (copy only ca.pem, governance.p7s and each robot's own
# NAME directory there).
set -euo pipefail

die() { printf 'make_security: error: %s\n' "$*" >&2; exit 2; }
usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; }

out=""
robots=""
days=3650
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --robots) robots="${2:?--robots needs robot ids}"; shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    --identity) extra+=("${2:?--identity needs NAME[:TOPIC,...]}"); shift 2 ;;
    *) die "unknown argument $1 (see --help)" ;;
  esac
done
[[ -n "$out" ]] || die "no --out DIR"
[[ -n "$robots" ]] || die "no --robots (the fleet's robot ids, e.g. \"1 2 3\")"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || die "--days wants a positive number, got '$days'"
for id in $robots; do
  [[ "$id" =~ ^[1-9][0-9]*$ ]] || die "--robots: not a robot id: '$id'"
done
command -v openssl >/dev/null || die "openssl is missing (apt install openssl)"

mkdir -p "$out"
cd "$out"
umask 077

# Valid from a day ago: a robot whose clock is a little behind still accepts them.
not_before="$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'

# The CA: ECDSA P-256, self-signed.
if [[ ! -f ca.key ]]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
  openssl req -new -x509 -key ca.key -out ca.pem -days "$days" \
    -subj "/O=REACT fleet/CN=REACT fleet CA" 2>/dev/null
fi

# A document signed by the CA (S/MIME, as the Access-Permissions plugin reads it).
sign() { openssl smime -sign -in "$1" -text -out "$2" -signer ca.pem -inkey ca.key; }

cat > governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign governance.xml governance.p7s

# identity NAME TOPIC...: a key, a certificate signed by the CA, permissions to publish TOPICs.
identity() {
  local name="$1" topic publish=""
  shift
  mkdir -p "$name"
  openssl ecparam -name prime256v1 -genkey -noout -out "$name/key.pem" 2>/dev/null
  openssl req -new -key "$name/key.pem" -subj "/O=REACT fleet/CN=$name" -out "$name/cert.csr" \
    2>/dev/null
  openssl x509 -req -in "$name/cert.csr" -CA ca.pem -CAkey ca.key -CAcreateserial \
    -days "$days" -out "$name/cert.pem" 2>/dev/null
  rm -f "$name/cert.csr"
  local subject
  subject="$(openssl x509 -in "$name/cert.pem" -noout -subject -nameopt RFC2253)"
  subject="${subject#subject=}"
  for topic in "$@"; do publish+="<topic>$topic</topic>"; done
  [[ -z "$publish" ]] || publish="<publish><topics>$publish</topics></publish>"
  cat > "$name/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        $publish
        <subscribe><topics><topic>react/*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$name/permissions.xml" "$name/permissions.p7s"
}

identity manager react/formation
identity sim_bridge react/robot_state react/scan react/obstacles react/map
identity inspect
for id in $robots; do identity "agent$id" react/trajectory react/agent_status; done
for spec in "${extra[@]}"; do
  name="${spec%%:*}"
  [[ "$name" =~ ^[a-z][a-z0-9_]*$ ]] || die "--identity: not a name: '$name'"
  topics=""
  [[ "$spec" == *:* ]] && topics="${spec#*:}"
  # shellcheck disable=SC2086
  identity "$name" ${topics//,/ }
done
chmod 644 ca.pem governance.p7s ./*/cert.pem ./*/permissions.p7s
printf 'make_security: %s: CA, governance and identities %s\n' "$out" \
  "$(ls -d ./*/ | tr -d './' | tr '\n' ' ')" >&2
