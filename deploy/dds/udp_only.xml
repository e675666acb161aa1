<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile: UDPv4 only (no shared memory, no data sharing), for agents on separate
     machines, or network namespaces, where traffic must cross the network. Use with
     SWARMSWEEP_DDS_PROFILE=deploy/dds/udp_only.xml or --dds-profile; combine with a discovery
     server through ROS_DISCOVERY_SERVER=IP:PORT (see README "Separate machines"). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmsweep_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarmsweep_udp_only" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>swarmsweep_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
