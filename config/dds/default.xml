<?xml version="1.0" encoding="UTF-8" ?>
<!--
  REACT fleet default Fast DDS profile: Fast DDS's built-in transports (UDPv4 and, between
  processes on one host, shared memory), multicast discovery.
  Selected by config/react.yaml (dds.profiles_file) or FASTRTPS_DEFAULT_PROFILES_FILE.
  Use udp_only.xml between docker containers without a shared IPC namespace.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="react_participant" is_default_profile="true">
      <rtps>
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
