#!/usr/bin/env bash
# A test PKI for DDS Security (docs/security.md), made with openssl: an identity CA,
# a permissions CA, the signed governance document, and per identity a certificate,
# its private key and its signed permissions. Both Fast DDS and Cyclone DDS read
# these files (the standard builtin plugins: PKI-DH, Access-Permissions,
# AES-GCM-GMAC).
#
#   deploy/security/make_pki.sh [--days N] [--domains MIN-MAX] OUT IDENTITY...
#
# --domains: the DDS domain ids the documents cover (default 0-230; Cyclone 0.10 cannot
# parse ids above 230 there, so secured deployments use domains 0-230).
#
# IDENTITY is ROLE or ROLE:ID; its name (file names, certificate CN, permission grant)
# is ROLE or ROLE_ID:
#   agent:ID     publishes v2x/agent_info, v2x/detections, v2x/ego_detections in the
#                partition ID only (so an agent can speak for itself alone)
#   fusion       publishes v2x/fused_objects, v2x/fused_detections
#   risk         publishes v2x/predictions, v2x/risk_map
#   planner:ID   publishes plans (v2x/plan, VARIANT/plan) in the partition ID only
#   world        publishes v2x/clock, v2x/ground_truth; reads the plans
#   observer     publishes nothing but v2x/status; reads every topic (recorder,
#                launcher, watch)
# Every identity publishes v2x/status and reads what its role reads (the defaults of
# the role executables); nothing else is allowed (default DENY).
#
# Layout of OUT (existing CAs are reused, so identities can be added later):
#   ca/identity_ca.pem, ca/identity_ca.key, ca/permissions_ca.pem, ca/permissions_ca.key
#   governance.xml, governance.p7s
#   NAME/cert.pem, NAME/key.pem, NAME/permissions.xml, NAME/permissions.p7s,
#   NAME/dds_security.yaml   (the `security:` section of a DdsConfig, absolute paths)
#
# The governance document protects discovery, liveliness and every topic's metadata
# and payload with encryption, and admits no unauthenticated participant.
# Test keys: unencrypted on disk, P-256 ECDSA, valid for --days (default 3650) days.
set -euo pipefail

die() { echo "make_pki.sh: $*" >&2; exit 2; }
usage() { sed -n '2,34p' "$0" | sed 's/^# \{0,1\}//'; }

DAYS=3650
DOMAIN_MIN=0
DOMAIN_MAX=230  # Cyclone 0.10 refuses to parse ids above 230 in these documents (measured)
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --days) [ $# -ge 2 ] || die "--days needs a number"; DAYS=$2; shift 2 ;;
    --domains)
      [ $# -ge 2 ] || die "--domains needs MIN-MAX"
      [[ "$2" =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains '$2': expected MIN-MAX, e.g. 0-232"
      DOMAIN_MIN=${BASH_REMATCH[1]} DOMAIN_MAX=${BASH_REMATCH[2]}
      [ "$DOMAIN_MIN" -le "$DOMAIN_MAX" ] && [ "$DOMAIN_MAX" -le 230 ] ||
        die "--domains '$2': expected MIN <= MAX <= 230 (Cyclone reads no higher id)"
      shift 2 ;;
    --) shift; break ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) break ;;
  esac
done
[[ "$DAYS" =~ ^[1-9][0-9]*$ ]] || die "--days '$DAYS': expected a positive number"
[ $# -ge 2 ] || { usage >&2; exit 2; }
command -v openssl > /dev/null || die "openssl not found (apt-get install openssl)"

OUT=$1; shift
mkdir -p "$OUT/ca"
OUT=$(cd "$OUT" && pwd)

# Certificates and keys -------------------------------------------------------------
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2> /dev/null; }

make_ca() {  # NAME SUBJECT
  local key="$OUT/ca/$1.key" cert="$OUT/ca/$1.pem"
  [ -f "$key" ] && [ -f "$cert" ] && return 0
  new_key "$key"
  openssl req -x509 -new -key "$key" -subj "$2" -days "$DAYS" -sha256 -out "$cert" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
}

sign_smime() {  # IN OUT: clear-signed S/MIME by the permissions CA
  openssl smime -sign -text -in "$1" -out "$2" \
    -signer "$OUT/ca/permissions_ca.pem" -inkey "$OUT/ca/permissions_ca.key"
}

make_ca identity_ca "/O=CooperRisk test PKI/CN=CooperRisk identity CA"
make_ca permissions_ca "/O=CooperRisk test PKI/CN=CooperRisk permissions CA"

domains_xml="<domains><id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range></domains>"

# Governance: one rule for the domain range, every topic protected ---------------------
cat > "$OUT/governance.xml" << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      $domains_xml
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
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign_smime "$OUT/governance.xml" "$OUT/governance.p7s"

# Permissions -------------------------------------------------------------------------
topics_xml() { local t; printf '<topics>'; for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; printf '</topics>'; }
# criterion KIND PARTITION TOPIC...: PARTITION "" = the default partition only.
criterion() {
  local kind=$1 partition=$2; shift 2
  printf '        <%s>%s' "$kind" "$(topics_xml "$@")"
  if [ -n "$partition" ]; then printf '<partitions><partition>%s</partition></partitions>' "$partition"; fi
  printf '</%s>\n' "$kind"
}

COMMON_READS=(v2x/clock v2x/ground_truth v2x/status)
AGENT_TOPICS=(v2x/agent_info v2x/detections v2x/ego_detections)

rules_for() {  # ROLE ID
  local role=$1 id=$2
  case "$role" in
    agent)
      criterion publish "$id" "${AGENT_TOPICS[@]}"
      criterion subscribe "" "${COMMON_READS[@]}" ;;
    fusion)
      criterion publish "" v2x/fused_objects v2x/fused_detections
      criterion subscribe "*" "${AGENT_TOPICS[@]}"
      criterion subscribe "" "${COMMON_READS[@]}" ;;
    risk)
      criterion publish "" v2x/predictions v2x/risk_map
      criterion subscribe "" v2x/fused_objects "${COMMON_READS[@]}" ;;
    planner)
      criterion publish "$id" "*/plan"
      criterion subscribe "" v2x/risk_map v2x/predictions "${COMMON_READS[@]}" ;;
    world)
      criterion publish "" v2x/clock v2x/ground_truth
      criterion subscribe "*" "*/plan"
      criterion subscribe "" v2x/status ;;
    observer)
      criterion subscribe "*" "*"
      criterion subscribe "" "*" ;;
  esac
  criterion publish "" v2x/status
}

not_before=$(date -u -d '1 day ago' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "$DAYS days" +%Y-%m-%dT%H:%M:%S)

for identity in "$@"; do
  role=${identity%%:*}
  id=""
  [[ "$identity" == *:* ]] && id=${identity#*:}
  case "$role" in
    agent|planner) [ -n "$id" ] || die "'$identity': $role needs an id ($role:ID, e.g. $role:cav1)" ;;
    fusion|risk|world|observer) [ -z "$id" ] || [[ "$id" =~ ^[A-Za-z0-9_]+$ ]] ||
                                  die "'$identity': the id may hold letters, digits and '_'" ;;
    *) die "'$identity': unknown role '$role' (agent, fusion, risk, planner, world, observer)" ;;
  esac
  [ -z "$id" ] || [[ "$id" =~ ^[A-Za-z0-9_]+$ ]] || die "'$identity': the id may hold letters, digits and '_'"
  name=$role
  [ -n "$id" ] && name=${role}_$id
  dir="$OUT/$name"
  mkdir -p "$dir"

  new_key "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "/CN=$name" -out "$dir/cert.csr"
  openssl x509 -req -in "$dir/cert.csr" -CA "$OUT/ca/identity_ca.pem" -CAkey "$OUT/ca/identity_ca.key" \
    -CAcreateserial -CAserial "$OUT/ca/identity_ca.srl" -days "$DAYS" -sha256 -out "$dir/cert.pem" \
    -extfile <(printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n') \
    2> /dev/null
  rm -f "$dir/cert.csr"

  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
    echo '  <permissions>'
    echo "    <grant name=\"$name\">"
    echo "      <subject_name>CN=$name</subject_name>"
    echo "      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>"
    echo '      <allow_rule>'
    echo "        $domains_xml"
    rules_for "$role" "$id"
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$dir/permissions.xml"
  sign_smime "$dir/permissions.xml" "$dir/permissions.p7s"

  cat > "$dir/dds_security.yaml" << EOF
# DDS Security files of identity '$name' (deploy/security/make_pki.sh).
identity_ca: $OUT/ca/identity_ca.pem
identity_certificate: $dir/cert.pem
private_key: $dir/key.pem
permissions_ca: $OUT/ca/permissions_ca.pem
governance: $OUT/governance.p7s
permissions: $dir/permissions.p7s
EOF
  echo "$name"
done
