<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 profiles of the recorder (services/recorder) and of hexapod-log replay.
  The participant discovers like deploy/qos/single_host.xml (UDPv4 on loopback, unicast initial
  peers) but takes data over UDPv4 only, with 4 MiB socket buffers: measured with
  `hexapod-bench recorder` on this 2-vCPU VM, 8 topics at 1 kHz cost the recorder 28 % of a core
  over SHM and 16 % over UDP loopback (SHM wakes a thread per message here; docs/benchmarks.md: SHM is no
  faster than UDP on 2 vCPUs). The SHM descriptor is kept for hosts where it pays off.
  Reader: RELIABLE, KEEP_ALL, deep resource limits, dynamic payload memory (types are opaque to
  the recorder, sizes unknown in advance). The recorder mirrors each discovered writer's
  reliability, durability, ownership and data representation on top of this profile (a
  RELIABLE reader cannot match a BEST_EFFORT writer): reliable writers are recorded without
  loss; best-effort writers (the 1 kHz loop topics) as delivered, with gaps reported.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>recorder_shm</transport_id>
      <type>SHM</type>
      <segment_size>8388608</segment_size>
      <port_queue_capacity>8192</port_queue_capacity>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>recorder_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="recorder.participant">
    <rtps>
      <name>recorder</name>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>recorder_udp</transport_id>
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

  <!-- Every recorded topic. max_samples >= max_instances * max_samples_per_instance. -->
  <!-- heartbeatResponseDelay 1 ms: it must stay below the writers' heartbeat period (10 ms for
       replay.writer / command.writer): with 20 ms (most likely: every heartbeat postponed the ACKNACK) the writers' keep-all
       histories filled and a 600 s reliable run collapsed from 1 kHz to ~20 Hz (zero gaps, but
       flow-controlled). -->
  <data_reader profile_name="recorder.reader">
    <topic>
      <historyQos><kind>KEEP_ALL</kind></historyQos>
      <resourceLimitsQos>
        <max_samples>100000</max_samples>
        <max_instances>10</max_instances>
        <max_samples_per_instance>10000</max_samples_per_instance>
        <allocated_samples>1000</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <times>
      <heartbeatResponseDelay><nanosec>1000000</nanosec></heartbeatResponseDelay>
    </times>
    <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
  </data_reader>

  <!-- The recorder's own Health heartbeat (dds::ServiceHealth): as in single_host.xml. -->
  <data_writer profile_name="health.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <deadline><period><nanosec>500000000</nanosec></period></deadline>
      <liveliness>
        <kind>AUTOMATIC</kind>
        <lease_duration><sec>1</sec></lease_duration>
        <announcement_period><nanosec>250000000</nanosec></announcement_period>
      </liveliness>
    </qos>
    <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
  </data_writer>

  <!-- hexapod-log replay and the recorder benchmark's burst writer: reliable and
       keep-all, so a replay or a burst is flow-controlled instead of dropping samples. -->
  <data_writer profile_name="replay.writer">
    <topic>
      <historyQos><kind>KEEP_ALL</kind></historyQos>
      <resourceLimitsQos>
        <max_samples>20000</max_samples>
        <max_instances>1</max_instances>
        <max_samples_per_instance>20000</max_samples_per_instance>
        <allocated_samples>1000</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <times><heartbeatPeriod><nanosec>10000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
  </data_writer>

  <!-- Best-effort variant (as loop.writer), for replaying or benchmarking loop topics as the
       services publish them. -->
  <data_writer profile_name="replay.best_effort.writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
  </data_writer>
</profiles>
