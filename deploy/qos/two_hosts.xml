<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 profiles: TWO hosts. The latency-critical loop (hexapod_sim or hardware,
  encoder_io, state_estimator, controller, actuator_io) on the tracker computer, the planner,
  recorder and TCS link on the dome computer. UDPv4 only (shared memory cannot cross hosts;
  same-host pairs still talk over UDP loopback). Discovery WITHOUT multicast:
    hexapod.participant        - discovery-server CLIENT of a server on the tracker computer:
                                   setsid fastdds discovery -i 0 -l 10.77.0.1 -p 11811
                                 (with the server down nothing is discovered: no multicast fallback)
    hexapod.participant.peers  - SIMPLE discovery with static unicast peers (both hosts), no server.
  Addresses: tracker 10.77.0.1, dome 10.77.0.2 (edit for the site; also used by the
  network-namespace test setup). Endpoint profiles are the same as single_host.xml, with
  faster reliable heartbeats for the lossy link.

  The default stays the discovery server: tests/integration/two_hosts.sh (ctest two_hosts_loop)
  runs every process with hexapod.participant, i.e. through the server; the .peers profile is
  the alternative and is not run by a test.
  START A PARTICIPANT ONLY ONCE ITS HOST'S INTERFACE IS RUNNING. Fast DDS 2.9 reads the
  interfaces once, at participant creation. It skips those not flagged IFF_RUNNING, and with only
  loopback left it announces 127.0.0.1 as its unicast locators for good. The server and the other
  host then answer to 127.0.0.1 on their own host, and that participant never discovers
  anybody. This does not depend on the discovery kind (SIMPLE with peers announces the same
  locators). It was the cause of the two-host test's random failures: the dome's veth end was
  UP but not yet RUNNING for ~1 s after link-up. On a real computer: start the services after
  network-online.target.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="hexapod.participant">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports><transport_id>udp</transport_id></userTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.77.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
          <clientAnnouncementPeriod><nanosec>250000000</nanosec></clientAnnouncementPeriod>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>

  <participant profile_name="hexapod.participant.peers">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports><transport_id>udp</transport_id></userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          <locator><udpv4><address>10.77.0.1</address></udpv4></locator>
          <locator><udpv4><address>10.77.0.2</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>


  <!-- loop: 1 kHz control data (SensorLengths, PlatformState, Setpoint, ActuatorCommand,
       ActuatorFeedback, simulated hardware). Newest sample wins: best effort, keep last.
       No DEADLINE and no LIVELINESS QoS here on purpose (as single_host.xml, which says why:
       a timer re-armed or a liveliness assertion on every sample); data sharing is off on every
       endpoint (it cannot cross hosts, and same-host pairs keep to UDP like the rest). The controller's own 0.5 ms staleness timer
       is the safety mechanism; Health carries the deadline instead. Readers keep 4 so a late loop thread does not lose a sample the
       listener has already handed over.
       Tried for the recorder (zero gaps): RELIABLE, KEEP_LAST 200, 50 ms heartbeat. hexapod-bench
       realtime, 30 s, 3 alternating pairs on the loaded 2-vCPU VM: latency p50 381/506/464 us
       vs 332/388/429 us best effort (worse in every pair, +76 us in the median), raw hop p50 +16 us,
       in_time the same; so the loop stays best effort (see services/recorder/README.md). -->
  <data_writer profile_name="loop.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
  </data_writer>
  <data_reader profile_name="loop.reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
  </data_reader>

  <!-- monitor: tools and tests observing loop topics (no deadline: they may start late). -->
  <data_reader profile_name="monitor.reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
  </data_reader>
  <data_writer profile_name="monitor.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
  </data_writer>

  <!-- health: heartbeats (10 Hz) and state changes. Reliable, late joiners get the last one
       (transient local); deadline 500 ms (5 missed heartbeats) and liveliness lease 1 s so a
       dead or stuck service is noticed. -->
  <data_writer profile_name="health.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <deadline><period><nanosec>500000000</nanosec></period></deadline>
      <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration><announcement_period><nanosec>250000000</nanosec></announcement_period></liveliness>
    </qos>
    <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
  </data_writer>
  <data_reader profile_name="health.reader">
    <!-- Health is keyed by service: depth 8 per service, room for 32 services. -->
    <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      <resourceLimitsQos><max_samples>256</max_samples><max_instances>32</max_instances><max_samples_per_instance>8</max_samples_per_instance></resourceLimitsQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <deadline><period><nanosec>500000000</nanosec></period></deadline>
      <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration></liveliness>
    </qos>
  </data_reader>

  <!-- command: HexapodCommand, CommandAck, SimFault. Reliable, nothing dropped, volatile (an old
       command must never run late). Fast heartbeats so a lost packet is repaired in ~10 ms. -->
  <data_writer profile_name="command.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <times><heartbeatPeriod><nanosec>10000000</nanosec></heartbeatPeriod></times>
  </data_writer>
  <data_reader profile_name="command.reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
  </data_reader>
  <!-- status: HexapodStatus (20 Hz) and HexapodEvent. Reliable; late joiners get the current
       status at once and the last state changes (transient local). -->
  <data_writer profile_name="status.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
  </data_writer>
  <data_reader profile_name="status.reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
  </data_reader>
  <data_writer profile_name="event.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
  </data_writer>
  <data_reader profile_name="event.reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
  </data_reader>
  <!-- telescope: TelescopeState from the TCS (10-20 Hz). Only the newest state matters, and a
       late joiner (a restarted controller) must get it at once: reliable, transient local,
       keep last 1 on both sides. -->
  <data_writer profile_name="telescope.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
  </data_writer>
  <data_reader profile_name="telescope.reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos><data_sharing><kind>OFF</kind></data_sharing>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
  </data_reader>
</profiles>
