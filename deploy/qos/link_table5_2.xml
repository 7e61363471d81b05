<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The radio links of Table 5.2 (Sec. 5.6.6) for the stack runs of the DSHT experiments
  (deploy/scenarios/dsht/table5_2_exp*.yaml with deploy/launch.sh, docs/results/dsht.md): one
  participant profile per row, mrnav_link_t52_exp<k> with the row's mean delay 1/alpha
  (mrnav.link.delay_mean_s) and drop probability beta (mrnav.link.drop_probability). Row 1 is
  the clean link (launch.sh option link clean). Row 9 drops every message (beta = 1; the text gives
  no delay). The planners put only the planning-success signals on this participant (the radio,
  docs/links.md); their QoS class is BEST_EFFORT, so every signal meets the row's medium once,
  as in the lab, with no DDS repair. Same mechanism and rules as link_template.xml (how the
  impairment is installed, why shared memory, data sharing and intra-process delivery are off);
  the link seed is mixed with the robot id and the run's seed (the launch.sh seed option).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp2_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp3_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp4_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp5_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp6_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp7_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp8_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrnav_t52_exp9_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Table 5.2 experiment 2: 1/alpha = 1 s, beta = 0 -->
    <participant profile_name="mrnav_link_t52_exp2">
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
          <transport_id>mrnav_t52_exp2_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>1</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5202</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 3: 1/alpha = 1 s, beta = 0.1 -->
    <participant profile_name="mrnav_link_t52_exp3">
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
          <transport_id>mrnav_t52_exp3_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0.1</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>1</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5203</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 4: 1/alpha = 2 s, beta = 0.1 -->
    <participant profile_name="mrnav_link_t52_exp4">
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
          <transport_id>mrnav_t52_exp4_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0.1</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>2</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5204</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 5: 1/alpha = 2 s, beta = 0.2 -->
    <participant profile_name="mrnav_link_t52_exp5">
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
          <transport_id>mrnav_t52_exp5_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0.2</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>2</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5205</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 6: 1/alpha = 10 s, beta = 0.2 -->
    <participant profile_name="mrnav_link_t52_exp6">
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
          <transport_id>mrnav_t52_exp6_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0.2</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>10</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5206</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 7: 1/alpha = 10 s, beta = 0.5 -->
    <participant profile_name="mrnav_link_t52_exp7">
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
          <transport_id>mrnav_t52_exp7_udp</transport_id>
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
              <value>10</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5207</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 8: 1/alpha = 10 s, beta = 0.75 -->
    <participant profile_name="mrnav_link_t52_exp8">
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
          <transport_id>mrnav_t52_exp8_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>0.75</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>10</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5208</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Table 5.2 experiment 9: 1/alpha = -, beta = 1 -->
    <participant profile_name="mrnav_link_t52_exp9">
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
          <transport_id>mrnav_t52_exp9_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrnav.link.drop_probability</name>
              <value>1</value>
            </property>
            <property>
              <name>mrnav.link.delay_mean_s</name>
              <value>0</value>
            </property>
            <property>
              <name>mrnav.link.seed</name>
              <value>5209</value>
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
