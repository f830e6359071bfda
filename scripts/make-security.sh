#!/usr/bin/env bash
# scripts/make-security.sh DIR: the DDS Security files of a grapple mission (docs/security.md),
# with openssl only:
#   DIR/ca.pem, DIR/ca.key            the CA (EC P-256, self-signed): identity CA and permissions CA
#   DIR/governance.xml, .p7s          the domain's rules, signed by the CA (clear-signed S/MIME)
#   DIR/<identity>/cert.pem, key.pem  the identity's certificate (signed by the CA) and EC P-256 key
#   DIR/<identity>/permissions.xml, .p7s  what it may publish and subscribe, signed by the CA
# for every identity below: one per participant name (what each announces), plus `guest`, which
# may subscribe to every topic and publish none (a valid identity without write permission).
# Valid from now for 10 years. grapple participants load DIR with --secure DIR.
#
# Options:
#   --force                   write into an existing DIR (its files are replaced)
#   --protection KIND         ENCRYPT (default) | SIGN | NONE: what governance asks for discovery,
#                             liveliness, whole RTPS messages, submessages and payloads
#   --rtps-protection KIND    override for whole RTPS messages only (default: NONE; see
#                             docs/security.md: submessages and payloads are protected already)
set -euo pipefail

usage() {
  echo "usage: $0 [--force] [--protection ENCRYPT|SIGN|NONE] [--rtps-protection ENCRYPT|SIGN|NONE] DIR" >&2
  exit 2
}
die() {
  echo "make-security.sh: $*" >&2
  exit 1
}

force=0
protection=ENCRYPT
rtps_protection=NONE
dir=""
kind() {  # validates a protection kind, upper-cased
  local k
  k="$(echo "$2" | tr '[:lower:]' '[:upper:]')"
  case "$k" in
    ENCRYPT | SIGN | NONE) echo "$k" ;;
    *) die "$1 '$2': not a protection kind (ENCRYPT, SIGN, NONE)" ;;
  esac
}
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    --protection) [ $# -ge 2 ] || usage; protection="$(kind --protection "$2")"; shift ;;
    --rtps-protection) [ $# -ge 2 ] || usage; rtps_protection="$(kind --rtps-protection "$2")"; shift ;;
    -h | --help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$dir" ] || die "one DIR only (got '$dir' and '$1')"; dir="$1" ;;
  esac
  shift
done
[ -n "$dir" ] || usage
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
if [ -e "$dir" ] && [ ! -d "$dir" ]; then die "'$dir' exists and is not a directory"; fi
if [ -d "$dir" ] && [ -n "$(ls -A "$dir")" ] && [ "$force" -eq 0 ]; then
  die "'$dir' exists and is not empty: give --force to replace its files, or another DIR"
fi
mkdir -p "$dir" || die "cannot create '$dir'"
[ -w "$dir" ] || die "'$dir' is not writable"
dir="$(cd "$dir" && pwd)"

# Who publishes what (from participants/*: each participant's createWriter calls). Subscribing
# is allowed to every topic for every identity (all of them are the mission's own).
declare -A publishes=(
# Every participant of a mission also publishes its own grapple/heartbeat.
  [plant]="grapple/step_state grapple/initial_state grapple/clock grapple/robot_state grapple/target_state grapple/contact_event grapple/contact_trace grapple/capture_event grapple/mission_status grapple/heartbeat"
  [controller]="grapple/actuator_command grapple/mission_status grapple/heartbeat"
  [capture-planner]="grapple/capture_plan grapple/heartbeat"
  [detumbler]="grapple/detumble_plan grapple/heartbeat"
  [logger]="grapple/heartbeat"
  [launch]=""
  [monitor]=""
  # grapple-replay writes back whatever topics its log holds (its own run id: never give this
  # identity to a host near a live mission; docs/security.md).
  [replay]="*"
  [guest]=""
)
identities=(plant controller capture-planner detumbler logger launch monitor replay guest)
days=3650
not_before="$(date -u +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+10 years" +%Y-%m-%dT%H:%M:%S)"
log="$dir/.openssl.log"
: >"$log"
ossl() { openssl "$@" >>"$log" 2>&1 || die "openssl $1 failed (see $log)"; }

# The CA.
ossl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
ossl req -new -x509 -sha256 -key "$dir/ca.key" -out "$dir/ca.pem" -days "$days" -subj "/O=grapple/CN=grapple CA"
chmod 600 "$dir/ca.key"

# Signs XML into .p7s: clear-signed S/MIME with a text/plain part, which is what both vendors'
# access-control plugins read (SMIME_read_PKCS7, then PKCS7_verify with PKCS7_TEXT). A PEM
# PKCS7 (-outform PEM) is not S/MIME: SMIME_read_PKCS7 does not read it.
sign() {
  ossl smime -sign -in "$1" -text -out "$2" -signer "$dir/ca.pem" -inkey "$dir/ca.key"
}

# Governance: no unauthenticated participant, join access control, and on every topic read and
# write access control with the chosen protection. Domains 0..230, not 232: Cyclone 0.10's
# access-control parser refuses an id above 230 (access_control_parser.c), the whole file with it.
cat >"$dir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- grapple governance (scripts/make-security.sh): every participant authenticated, protection $protection -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$protection</discovery_protection_kind>
      <liveliness_protection_kind>$protection</liveliness_protection_kind>
      <rtps_protection_kind>$rtps_protection</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$protection</metadata_protection_kind>
          <data_protection_kind>$protection</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$dir/governance.xml" "$dir/governance.p7s"

topics_xml() {  # one <topic> per word of $1, never glob-expanded ("*" is a topic expression)
  local t list
  read -ra list <<<"$1"
  for t in "${list[@]}"; do printf '              <topic>%s</topic>\n' "$t"; done
}

for id in "${identities[@]}"; do
  d="$dir/$id"
  mkdir -p "$d"
  ossl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
  chmod 600 "$d/key.pem"
  ossl req -new -sha256 -key "$d/key.pem" -out "$d/cert.csr" -subj "/O=grapple/CN=$id"
  ossl x509 -req -sha256 -in "$d/cert.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" -CAcreateserial \
    -out "$d/cert.pem" -days "$days"
  rm -f "$d/cert.csr"
  publish=""
  if [ -n "${publishes[$id]}" ]; then
    publish="          <publish>
            <topics>
$(topics_xml "${publishes[$id]}")
            </topics>
            <partitions><partition>*</partition></partitions>
          </publish>"
  fi
  cat >"$d/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- grapple permissions of '$id' (scripts/make-security.sh): subscribe to every topic, publish only its own -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$id">
      <subject_name>CN=$id,O=grapple</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
$publish
          <subscribe>
            <topics><topic>*</topic></topics>
            <!-- the run id is the DDS partition: every run -->
            <partitions><partition>*</partition></partitions>
          </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$d/permissions.xml" "$d/permissions.p7s"
done
rm -f "$dir/ca.srl" "$log"

echo "make-security.sh: wrote $dir:"
echo "  ca.pem (CA certificate, EC P-256), ca.key (its key: keep it off the mission hosts)"
echo "  governance.xml, governance.p7s (authentication required; discovery, liveliness, submessages and payloads: $protection; RTPS messages: $rtps_protection)"
for id in "${identities[@]}"; do
  echo "  $id/cert.pem, key.pem, permissions.xml, permissions.p7s (publishes: ${publishes[$id]:-nothing})"
done
echo "  valid $not_before to $not_after (UTC)"
