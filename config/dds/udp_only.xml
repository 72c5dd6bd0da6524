<?xml version="1.0" encoding="UTF-8" ?>
<!--
  REACT fleet default Fast DDS profile (config/react.yaml, dds.profiles_file): UDPv4 only, no
  shared-memory transport; multicast discovery.
  It works between docker containers that do not share an IPC namespace (Fast DDS shared memory
  fails silently there: Fast-DDS issues 2624 and 5265) and across network namespaces, and on one
  2-core host it costs less CPU than shared memory (see shared_memory.xml).
  receiveBufferSize: 4 MiB per receiving socket instead of the kernel's default 208 KiB, which
  the bursts of discovery overflow at start-up and shutdown with many participants: the kernel
  then drops whatever comes next (react_bench system --robots 30, 2026-12-21: 39 240 datagrams
  dropped over the run with the default, 0 with 4 MiB; "udp_receive_buffer_errors" in its
  output). Linux caps it at net.core.rmem_max without an error (every REACT process then warns
  at start-up): raise that to 4194304 on a robot host (sysctl), or the buffer stays small.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>react_udpv4</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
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
