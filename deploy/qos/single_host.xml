<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 profiles: the whole system on ONE host (tracker computer, simulation, tests).
  Transports: UDPv4 restricted to the loopback interface (hexapod.participant), or shared
  memory + UDP loopback (hexapod.participant.shm); see the note at the participant profiles. Discovery: SIMPLE with unicast initial peers on
  127.0.0.1 (no multicast needed on lo); maxInitialPeersRange covers the participants of one
  domain (services + tools).
  Profile names used by the code (common/dds/include/hexapod/dds/topics.hpp):
    hexapod.participant, <kind>.writer / <kind>.reader for kind = loop, health, command, monitor.
  Domain id: given on the command line / in the service config, never here.
  Data sharing (Fast DDS's automatic shared-memory delivery between processes of one host) is
  OFF on every endpoint: it adds a listener thread per reader and inter-process mutexes in shared
  memory, the same priority-inversion hazard as the SHM transport below when SCHED_FIFO loop
  services and normally scheduled readers (planner, recorder, tools) share them.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>shm</transport_id>
      <type>SHM</type>
      <segment_size>2097152</segment_size>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <!-- hexapod.participant (the default): UDP loopback only. Measured here: shared memory is no
       faster than UDP loopback on 2 vCPUs, and its inter-process port mutexes are a priority-
       inversion hazard when SCHED_FIFO loop services share ports with normally scheduled ones
       (seen: "Interprocess mutex timeout when locking" thrown from a planner write while the
       FIFO loop saturated the CPUs). hexapod.participant.shm: shared memory + UDP loopback, for
       hosts where every participant runs at the same scheduling class
       (set common.participant_profile: "hexapod.participant.shm"). -->
  <participant profile_name="hexapod.participant">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>udp_loopback</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          <initialAnnouncements>
            <count>10</count>
            <period><nanosec>50000000</nanosec></period>
          </initialAnnouncements>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>

  <participant profile_name="hexapod.participant.shm">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>shm</transport_id>
        <transport_id>udp_loopback</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          <initialAnnouncements>
            <count>10</count>
            <period><nanosec>50000000</nanosec></period>
          </initialAnnouncements>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>

  <!-- loop: 1 kHz control data (SensorLengths, PlatformState, Setpoint, ActuatorCommand,
       ActuatorFeedback, simulated hardware). Newest sample wins: best effort, keep last.
       No DEADLINE and no LIVELINESS QoS here on purpose: Fast DDS 2.9 re-arms a deadline timer
       on every sample (writer and reader), which on this 2-core VM raised the loop's p99 latency
       from ~0.65 ms to ~3.5 ms and cost ~10 % CPU per process; a finite liveliness lease makes
       every write and every received sample assert liveliness through the participant's event
       thread: one more thread wake per sample (measured: ~1 000 context switches/s less per loop
       process without it, controller 28 -> 18 % of a core; a wake costs tens of microseconds on
       this paravirtualised VM). Liveliness of the services is on Health (lease 1 s). The controller's own 0.5 ms staleness timer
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
