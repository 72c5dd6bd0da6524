<?xml version="1.0" encoding="UTF-8" ?>
<!--
  REACT fleet Fast DDS profile with Fast DDS's built-in transports: UDPv4 and, between
  processes on one host, shared memory; multicast discovery. Select it with dds.profiles_file in
  config/react.yaml (or FASTRTPS_DEFAULT_PROFILES_FILE).
  Not the default: on a 2-core host the simulation costs more CPU with it than with
  udp_only.xml (react_bench system --robots 15, 2026-12-18: 189 % against 177 % total, 1.4 %
  against 1.0 % missed planning cycles). Never between docker containers without a shared IPC
  namespace, where shared memory fails silently.
  listenSocketBufferSize: 4 MiB for the built-in UDP transport's receiving sockets, as in
  udp_only.xml (see there).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="react_participant" is_default_profile="true">
      <rtps>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <!-- A vanished robot is forgotten after 10 s instead of Fast DDS's 20 s. -->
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
