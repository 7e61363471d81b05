<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Clean links (no impairment). Two participant profiles:
  - mrnav_link_clean: shared memory + UDPv4, what the stack uses when the link is not under
    study (same-host traffic takes shared memory, the rest UDP).
  - mrnav_link_clean_udp: UDPv4 only, the clean reference for what travels on the wire (and the
    baseline row of docs/links.md).
  Both list 127.0.0.1 as initial peer: CI-like sandboxes may have no multicast on lo, and
  unicast discovery to the local host still works there. maxInitialPeersRange = 32 makes
  discovery probe participant ids 0..31 on each initial peer (Fast DDS's default is 4, too few
  when every module of every robot is its own participant on one host; raise it with the number
  of participants per host). Transport ids are unique across deploy/qos/ because every file may
  be loaded into one process.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mrnav_clean_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_clean_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_clean_udp_only</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mrnav_link_clean">
      <rtps>
        <name>mrnav</name>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>mrnav_clean_shm</transport_id>
          <transport_id>mrnav_clean_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="mrnav_link_clean_udp">
      <rtps>
        <name>mrnav</name>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>mrnav_clean_udp_only</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
