#!/usr/bin/env bash
# secure_init.sh: the DDS Security files of a match, made with openssl (./quadsoccer secure init).
#
#   scripts/secure_init.sh [DIR] [--encrypt] [--red N] [--blue N] [--days D]
#                          [--participants LIST] [--not-before T --not-after T]
#
# Reads nothing but its flags (and DIR/ca when it exists: its two CAs are kept). Writes into
# DIR (default logs/secure):
#   ca/identity_ca.{pem,key}     the identity CA (signs every participant's certificate)
#   ca/permissions_ca.{pem,key}  the permissions CA (signs governance and permissions)
#   governance.xml, governance.p7s  discovery and liveliness protected, data signed
#                                (--encrypt: discovery, liveliness and data encrypted)
#   NAME/cert.pem, NAME/key.pem  per participant: sim, launcher, monitor, viewer,
#                                robot_red_1..N, robot_blue_1..N (N: 11, the most a team has)
#   NAME/permissions.{xml,p7s}   what NAME may publish and subscribe, in which partitions
# Keys are EC P-256, mode 0600. --participants sim,robot/red/1 remakes only those (their
# certificates valid from --not-before to --not-after, openssl times YYYYMMDDHHMMSSZ, which
# is how a test makes an expired certificate). Costs about 0.3 s of CPU per participant.
set -euo pipefail
set -f  # partition and topic patterns (robot/*, *) are words, not file globs

say() { echo "quadsoccer secure: $*" >&2; }
fail() { say "$*"; exit 2; }

dir=logs/secure
encrypt=0
red=11
blue=11
days=3650
participants=""
not_before=""
not_after=""
dir_given=0
while [ $# -gt 0 ]; do
  case "$1" in
    --encrypt) encrypt=1 ;;
    --red) red=${2:?--red needs a number}; shift ;;
    --blue) blue=${2:?--blue needs a number}; shift ;;
    --days) days=${2:?--days needs a number}; shift ;;
    --participants) participants=${2:?--participants needs a list}; shift ;;
    --not-before) not_before=${2:?--not-before needs a time}; shift ;;
    --not-after) not_after=${2:?--not-after needs a time}; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) fail "unknown option '$1'" ;;
    *) [ $dir_given = 0 ] || fail "one DIR only ('$1')"; dir=$1; dir_given=1 ;;
  esac
  shift
done
for n in "$red" "$blue"; do
  [[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -le 11 ] || fail "team size '$n' is not in 0..11"
done
[[ "$days" =~ ^[0-9]+$ ]] && [ "$days" -ge 1 ] || fail "--days '$days' is not a whole number >= 1"
if [ -n "$not_before$not_after" ]; then
  for t in "$not_before" "$not_after"; do
    [[ "$t" =~ ^[0-9]{14}Z$ ]] || fail "certificate time '$t' is not YYYYMMDDHHMMSSZ"
  done
fi
command -v openssl >/dev/null || fail "openssl is not installed"
mkdir -p "$dir/ca" || fail "cannot create $dir"
umask 077

ossl() { openssl "$@" 2>"$dir/.openssl.err" || { cat "$dir/.openssl.err" >&2; fail "openssl $1 failed"; }; }

# "robot/red/1" -> "robot_red_1": the folder and certificate name of a participant
file_name() { echo "${1//\//_}"; }

# A self-signed CA: ca/$1.pem and ca/$1.key, kept when they exist.
make_ca() {
  local name=$1 cn=$2
  [ -f "$dir/ca/$name.pem" ] && [ -f "$dir/ca/$name.key" ] && return 0
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/ca/$name.key"
  ossl req -x509 -new -key "$dir/ca/$name.key" -days "$days" -subj "/O=quadsoccer/CN=$cn" \
    -out "$dir/ca/$name.pem"
}

# A time in the permissions' format, $1 days from now.
iso_days() { date -u -d "@$(($(date +%s) + $1 * 86400))" +%Y-%m-%dT%H:%M:%S; }

# Signs $1.xml into $1.p7s with the permissions CA (S/MIME, as DDS Security wants).
sign() {
  ossl smime -sign -in "$1.xml" -text -out "$1.p7s" -signer "$dir/ca/permissions_ca.pem" \
    -inkey "$dir/ca/permissions_ca.key"
  chmod 0644 "$1.xml" "$1.p7s"
}

governance() {
  local kind=SIGN
  [ $encrypt = 1 ] && kind=ENCRYPT
  cat >"$dir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$kind</discovery_protection_kind>
      <liveliness_protection_kind>$kind</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$kind</metadata_protection_kind>
          <data_protection_kind>$kind</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$dir/governance"
}

# <publish> or <subscribe> of topics ($2, space separated) in partitions ($3).
rule() {
  local t p
  echo "        <$1><topics>"
  for t in $2; do echo "          <topic>$t</topic>"; done
  echo "        </topics><partitions>"
  for p in $3; do echo "          <partition>$p</partition>"; done
  echo "        </partitions></$1>"
}

# The allow rules of participant $1 (the topic and partition names of common/dds/types.hpp;
# 'robot/*' is every robot's partition, 'record/*' the frames due for recording).
rules() {
  case "$1" in
    sim)
      rule publish "qs_camera_frame qs_body_sensors" 'robot/*'
      rule publish qs_camera_frame 'record/*'
      rule publish "qs_game_state qs_referee_event" game
      rule publish qs_ground_truth truth
      rule subscribe qs_joint_command 'robot/*' ;;
    robot/*)
      rule publish "qs_joint_command qs_vision_report qs_robot_status qs_robot_belief" "$1"
      rule subscribe "qs_camera_frame qs_body_sensors" "$1"
      rule subscribe "qs_game_state qs_referee_event" game ;;
    launcher)
      rule subscribe "qs_game_state qs_referee_event" game
      rule subscribe qs_robot_status 'robot/*' ;;
    monitor | viewer) rule subscribe "*" "*" ;;
  esac
}

permissions() {
  local name=$1 f
  f=$(file_name "$1")
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$f">
      <subject_name>CN=$f,O=quadsoccer</subject_name>
      <validity><not_before>$(iso_days -1)</not_before><not_after>$(iso_days "$days")</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
EOF
    rules "$name"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/$f/permissions.xml"
  sign "$dir/$f/permissions"
}

# Certificate, key and permissions of participant $1.
participant() {
  local f d
  f=$(file_name "$1")
  d="$dir/$f"
  mkdir -p "$d"
  chmod 0755 "$d"
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$d/key.pem"
  chmod 0600 "$d/key.pem"
  ossl req -new -key "$d/key.pem" -subj "/O=quadsoccer/CN=$f" -out "$d/cert.csr"
  if [ -n "$not_before" ]; then
    ca_sign "$d" >/dev/null
  else
    ossl x509 -req -in "$d/cert.csr" -CA "$dir/ca/identity_ca.pem" -CAkey "$dir/ca/identity_ca.key" \
      -CAcreateserial -days "$days" -out "$d/cert.pem"
  fi
  rm -f "$d/cert.csr"
  chmod 0644 "$d/cert.pem"
  permissions "$1"
}

# Signs $1/cert.csr valid from $not_before to $not_after (openssl ca takes explicit dates).
ca_sign() {
  local work
  work=$(mktemp -d)
  touch "$work/index.txt"
  echo 01 >"$work/serial"
  cat >"$work/ca.cnf" <<EOF
[ca]
default_ca = qs
[qs]
database = $work/index.txt
serial = $work/serial
new_certs_dir = $work
default_md = sha256
policy = any
[any]
organizationName = supplied
commonName = supplied
EOF
  ossl ca -batch -config "$work/ca.cnf" -cert "$dir/ca/identity_ca.pem" -keyfile "$dir/ca/identity_ca.key" \
    -startdate "$not_before" -enddate "$not_after" -in "$1/cert.csr" -out "$1/cert.pem" -notext
  rm -rf "$work"
}

all_participants() {
  local n
  echo sim launcher monitor viewer
  for ((n = 1; n <= red; n++)); do echo "robot/red/$n"; done
  for ((n = 1; n <= blue; n++)); do echo "robot/blue/$n"; done
}

make_ca identity_ca "quadsoccer identity CA"
make_ca permissions_ca "quadsoccer permissions CA"
chmod 0644 "$dir/ca/identity_ca.pem" "$dir/ca/permissions_ca.pem"
governance
if [ -n "$participants" ]; then list=${participants//,/ }; else list=$(all_participants); fi
count=0
for p in $list; do
  case "$p" in
    sim | launcher | monitor | viewer | robot/red/[1-9] | robot/red/1[01] | robot/blue/[1-9] | robot/blue/1[01]) ;;
    *) fail "unknown participant '$p' (sim, launcher, monitor, viewer, robot/red/N, robot/blue/N)" ;;
  esac
  participant "$p"
  count=$((count + 1))
done
rm -f "$dir/.openssl.err" "$dir/ca/identity_ca.srl"
mode=signed
[ $encrypt = 1 ] && mode=encrypted
say "$dir: 2 CAs, governance ($mode data), $count participants"
