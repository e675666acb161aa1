#!/usr/bin/env bash
# Writes a Fast DDS profile for a swarm without multicast: UDPv4 only (no shared memory) and
# discovery through a Fast DDS discovery server (`fastdds discovery -i ID -l IP -p PORT`).
# The profile does what ROS_DISCOVERY_SERVER=IP:PORT with udp_only.xml does, in one file that can
# be copied to each machine.
# Usage: deploy/dds/make_discovery_profile.sh SERVER_IP[:PORT] [--server-id N] [--out FILE] [--server]
#   PORT defaults to 11811, N to 0 (the -i of `fastdds discovery`), FILE to standard output.
#   --server  the server's own profile instead (`fast-discovery-server -x FILE -i N -l IP -p PORT`).
# Then: --dds-profile FILE (or SWARMSWEEP_DDS_PROFILE=FILE) on every executable.
# Both ask for 4 MiB socket buffers (Linux caps them at net.core.rmem_max): with the OS default,
# a hundred clients announcing at once overflowed the server's and the world's sockets.
set -euo pipefail
usage() { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; }
server="" id=0 out="" role=client
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --server-id) id="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --server) role=server; shift ;;
    -*) echo "make_discovery_profile.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) server="$1"; shift ;;
  esac
done
[ -n "${server}" ] || { echo "make_discovery_profile.sh: give the server's address, IP[:PORT] (see --help)" >&2; exit 2; }
ip="${server%%:*}"
port=11811
[[ "${server}" == *:* ]] && port="${server##*:}"
[[ "${ip}" =~ ^([0-9]{1,3}\.){3}[0-9]{1,3}$ ]] || { echo "make_discovery_profile.sh: '${ip}' is not an IPv4 address" >&2; exit 2; }
[[ "${port}" =~ ^[0-9]+$ ]] && ((port > 0 && port < 65536)) || { echo "make_discovery_profile.sh: bad port '${port}'" >&2; exit 2; }
[[ "${id}" =~ ^[0-9]+$ ]] && ((id < 256)) || { echo "make_discovery_profile.sh: --server-id needs 0..255" >&2; exit 2; }
# The GUID prefix that `fastdds discovery -i ID` gives its server.
prefix="$(printf '44.53.%02x.5f.45.50.52.4f.53.49.4d.41' "${id}")"
buffers="<sendSocketBufferSize>4194304</sendSocketBufferSize>
      <listenSocketBufferSize>4194304</listenSocketBufferSize>"
if [ "${role}" = server ]; then
  profile="<?xml version=\"1.0\" encoding=\"UTF-8\"?>
<!-- Made by deploy/dds/make_discovery_profile.sh ${server} --server-id ${id} --server -->
<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">
  <profiles>
    <participant profile_name=\"swarmsweep_discovery_server\" is_default_profile=\"true\">
      <rtps>
        <prefix>${prefix}</prefix>
        ${buffers}
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${ip}</address><port>${port}</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>"
else
  profile="<?xml version=\"1.0\" encoding=\"UTF-8\"?>
<!-- Made by deploy/dds/make_discovery_profile.sh ${server} --server-id ${id} -->
<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmsweep_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name=\"swarmsweep_discovery_client\" is_default_profile=\"true\">
      <rtps>
        <userTransports>
          <transport_id>swarmsweep_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        ${buffers}
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix=\"${prefix}\">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>${ip}</address><port>${port}</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>"
fi
if [ -n "${out}" ]; then
  printf '%s\n' "${profile}" > "${out}"
else
  printf '%s\n' "${profile}"
fi
