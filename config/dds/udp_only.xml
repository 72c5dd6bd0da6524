<?xml version="1.0" encoding="UTF-8" ?>
<!--
  REACT fleet default Fast DDS profile (config/react.yaml, dds.profiles_file): UDPv4 only, no
  shared-memory transport; multicast discovery.
  It works between docker containers that do not share an IPC namespace (Fast DDS shared memory
  fails silently there: Fast-DDS issues 2624 and 5265) and across network namespaces, and on one
  2-core host it costs less CPU than shared memory (see shared_memory.xml).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>react_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="react_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>react_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>2</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
