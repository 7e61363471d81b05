<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Half-loss link of the DSHT system test (tests/system/dsht_stack_test.py): drop probability
  kappa = 0.5 and a mean delay delta = 0.1 s, so that signals are lost, late and re-ordered
  while a 4-robot run still ends in well under a minute. Same mechanism as link_lossy.xml.

  How the impairment is installed (docs/links.md): the mrnav.link.* properties below are read by
  mrnav::dds::Participant, which wraps the UDPv4 transport listed in <userTransports> in the
  project's impaired transport. On every send, the outgoing RTPS message (one datagram, all its
  destinations: "each message a robot broadcasts", Sec. 6.4.1.5) is dropped with
  probability kappa = mrnav.link.drop_probability; survivors are sent after a delay drawn from
  Exp(mean delta = mrnav.link.delay_mean_s) by a scheduler thread, so later datagrams overtake
  earlier ones (re-ordering). The random stream is seeded with mrnav.link.seed (mixed with the
  participant's seed salt, e.g. the robot id). Only the sender is impaired: this profile
  describes the link the participant's own messages travel on. Discovery traffic (builtin
  endpoints) is exempt unless mrnav.link.impair_discovery is true.

  Everything that would bypass the wire is off: no shared-memory transport
  (useBuiltinTransports false, UDPv4 only; the participant factory refuses an impaired profile
  that has one), data sharing (forced off by the factory on every reader and writer of an
  impaired participant) and intra-process delivery (library_settings below; a process-wide
  setting in Fast DDS 2.9, also forced by the factory).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mrnav_drop50_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mrnav_link_drop50">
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
          <transport_id>mrnav_drop50_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0.5</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>0.1</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>3</value>
            </property>
            <property>
              <name>mrnav.link.impair_discovery</name>
              <value>false</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>

  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
</dds>
