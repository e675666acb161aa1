#!/usr/bin/env bash
# Makes everything DDS Security needs for one swarm (openssl from Debian):
#   a CA; a key and certificate per participant (agent_0..agent_N-1, world, monitor, and
#   perception_0..perception_N-1 for the real backend's perception processes);
#   the governance document (authentication, access control and encryption on every topic);
#   a permissions document per participant; all signed by the CA; and a Fast DDS profile per
#   participant that turns the builtin plugins on (PKI-DH, Access-Permissions, AES-GCM-GMAC).
# Usage: deploy/security/make_security.sh OUT_DIR --agents N [--days 365]
# Then run each process with --dds-profile OUT_DIR/profile_<participant>.xml (or
# SWARMSWEEP_DDS_PROFILE). Keep OUT_DIR/ca.key off the vehicles.
set -euo pipefail
usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; }
out="" agents="" days=365
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --agents) agents="${2:-}"; shift 2 ;;
    --days) days="${2:-}"; shift 2 ;;
    -*) echo "make_security.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) out="$1"; shift ;;
  esac
done
[ -n "${out}" ] || { echo "make_security.sh: give the output folder (see --help)" >&2; exit 2; }
[[ "${agents}" =~ ^[1-9][0-9]*$ ]] || { echo "make_security.sh: --agents needs a positive number" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make_security.sh: openssl is missing (deploy/setup.sh installs it)" >&2; exit 1; }
mkdir -p "${out}"
out="$(cd "${out}" && pwd)"
cd "${out}"
log="${out}/openssl.log"
: > "${log}"

ossl() { openssl "$@" >> "${log}" 2>&1 || { echo "make_security.sh: openssl $1 failed (see ${log})" >&2; exit 1; }; }

# The CA (ECDSA P-256, as the builtin PKI-DH plugin expects).
ossl ecparam -name prime256v1 -genkey -noout -out ca.key
ossl req -x509 -new -key ca.key -sha256 -days "${days}" -subj "/O=swarmsweep/CN=swarmsweep CA" -out ca.pem

participants=(world monitor)
for ((i = 0; i < agents; i++)); do participants+=("agent_${i}" "perception_${i}"); done

now="$(date -u +%Y-%m-%dT%H:%M:%S)"
until="$(date -u -d "+${days} days" +%Y-%m-%dT%H:%M:%S)"

# Topics each kind of participant may publish and subscribe (idl/swarmsweep.idl, dds_setup.hpp).
# Everything an agent publishes is on its own topics, so agent N's certificate publishes only
# agent N's commands, status and radio.
topics() {  # topics PARTICIPANT publish|subscribe
  local p="$1" dir="$2" id
  case "${p}:${dir}" in
    world:publish) echo "swarmsweep/sensors/* swarmsweep/worlds swarmsweep/progress swarmsweep/result swarmsweep/view/* swarmsweep/perception/*" ;;
    world:subscribe) echo "swarmsweep/worlds swarmsweep/commands/* swarmsweep/agent_status/* swarmsweep/monitor_ack swarmsweep/telemetry/* swarmsweep/radio/*" ;;
    monitor:publish) echo "swarmsweep/monitor_ack" ;;
    monitor:subscribe) echo "swarmsweep/progress swarmsweep/result swarmsweep/agent_status/* swarmsweep/view/* swarmsweep/vehicle_state/*" ;;
    agent_*:publish)
      id="${p#agent_}"
      echo "swarmsweep/commands/${id} swarmsweep/agent_status/${id} swarmsweep/radio/${id} swarmsweep/vehicle_state/${id} swarmsweep/telemetry/${id}" ;;
    agent_*:subscribe)
      id="${p#agent_}"
      echo "swarmsweep/sensors/${id} swarmsweep/progress swarmsweep/radio/* swarmsweep/perception/${id}/*" ;;
    perception_*:publish) echo "swarmsweep/perception/${p#perception_}/*" ;;
    perception_*:subscribe) echo "swarmsweep/perception/${p#perception_}/*" ;;
  esac
}
topic_list() { local t; for t in $1; do printf '          <topic>%s</topic>\n' "${t}"; done; }

cat > governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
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
XML
ossl smime -sign -in governance.xml -text -out governance.smime -signer ca.pem -inkey ca.key

for p in "${participants[@]}"; do
  ossl ecparam -name prime256v1 -genkey -noout -out "${p}.key"
  ossl req -new -key "${p}.key" -subj "/O=swarmsweep/CN=${p}" -out "${p}.csr"
  ossl x509 -req -in "${p}.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days "${days}" -sha256 -out "${p}.pem"
  rm -f "${p}.csr"
  cat > "permissions_${p}.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${p}">
      <subject_name>CN=${p}, O=swarmsweep</subject_name>
      <validity><not_before>${now}</not_before><not_after>${until}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
$(topic_list "$(topics "${p}" publish)")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topic_list "$(topics "${p}" subscribe)")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  ossl smime -sign -in "permissions_${p}.xml" -text -out "permissions_${p}.smime" -signer ca.pem -inkey ca.key
  cat > "profile_${p}.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for participant ${p}: made by deploy/security/make_security.sh -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="swarmsweep_secure_${p}" is_default_profile="true">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://${out}/ca.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://${out}/${p}.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://${out}/${p}.key</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://${out}/ca.pem</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://${out}/governance.smime</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://${out}/permissions_${p}.smime</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
XML
done
chmod 600 ./*.key
echo "make_security.sh: CA, ${#participants[@]} identities, governance and permissions in ${out}"
