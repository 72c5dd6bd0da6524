<?xml version="1.0" encoding="UTF-8" ?>
<!--
  REACT fleet Fast DDS profile for networks without multicast (react.yaml, dds.profiles_file):
  every participant is a client of a Discovery Server (Debian's fastdds-tools:
  deploy/systemd/react-discovery-server.service, or `fast-discovery-server -i 0 -l ADDRESS
  -p 11811 -b` on one host) and learns of the others through it only; no multicast at all. The
  samples themselves go peer to peer, unicast, as with the other profiles. Set the server's
  address below (127.0.0.1: the server on this host). Participants that have discovered each
  other keep talking while the server is down; run it as a backup server (-b), so that a
  restarted server knows them and a participant started later is matched with them (README,
  "Discovery Server"; tests/system/system_test.cpp: SystemDiscoveryServer.*). The DDS domain
  does not separate fleets under one server: give each fleet a server of its own.
  UDPv4 only, 4 MiB receive buffers and the lease times as udp_only.xml.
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
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- fastdds discovery -i 0: the GUID prefix of server 0 -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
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
