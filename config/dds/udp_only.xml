<?xml version="1.0" encoding="UTF-8" ?>
<!--
  REACT fleet UDP-only Fast DDS profile: no shared-memory transport.
  Use it between docker containers that do not share an IPC namespace (Fast DDS shared memory
  fails silently there: Fast-DDS issues 2624 and 5265), across network namespaces, and on
  robots that talk to other hosts only.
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
