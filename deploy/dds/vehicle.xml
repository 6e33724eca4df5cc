<?xml version="1.0" encoding="UTF-8"?>
<!--
  mapunc DDS profiles for a vehicle: the services on the compute unit, sensor
  ECUs and outside participants (ROS 2, Cyclone DDS tools) on the vehicle's
  DDS network. No test or default uses this file; systemd units name it
  through MAPUNC_DDS_PROFILES (deploy/env/mapunc.env.in), participant profile
  "mapunc_vehicle".

  PLACEHOLDERS to set per vehicle before use (all marked VEHICLE-SPECIFIC):
    - 10.42.0.10         this computer's address on the DDS network interface
                         (e.g. a VLAN interface such as "eth-dds"); only that
                         interface and shared memory carry DDS traffic.
    - 10.42.0.10/.20/.30 the addresses of every computer running mapunc
                         participants (initial peers: unicast discovery, so
                         the network needs no multicast routing).
  Fast DDS 2.9 whitelists interfaces by address, not by name.

  The per-role QoS below is the same as configs/dds/localhost.xml (reasoning
  there and in docs/dds.md), so behaviour on the bench and in the vehicle
  matches. Camera images should stay on the computer that produces them
  (data-sharing); six raw 4.3 MB frames at 12 Hz (~310 MB/s) do not fit a
  1 GbE link - send JPEG across hosts.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Processes on the same computer: shared memory (and data-sharing for
           the bounded mapunc types). 8 MiB segments hold a whole camera
           frame should data-sharing be unavailable. -->
      <transport_descriptor>
        <transport_id>mapunc_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
      </transport_descriptor>
      <!-- Between computers: UDPv4 on the DDS network interface only. 4 MiB
           socket buffers (net.core.rmem_max / wmem_max must allow them) so a
           burst of fragments of a large sample is not dropped by the kernel. -->
      <transport_descriptor>
        <transport_id>mapunc_udp_vehicle</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <!-- VEHICLE-SPECIFIC: this computer's DDS network address. -->
          <address>10.42.0.10</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mapunc_vehicle">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>mapunc_shm</transport_id>
          <transport_id>mapunc_udp_vehicle</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A failed computer or process is noticed within 3 s. -->
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <!-- VEHICLE-SPECIFIC: this computer's DDS network address. -->
                <address>10.42.0.10</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- VEHICLE-SPECIFIC: every computer with mapunc participants. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>10.42.0.10</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.42.0.20</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>10.42.0.30</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- camera_image: one unkeyed, bounded topic per camera (~12 Hz, up to
         4.3 MB), so Fast DDS moves frames by data-sharing without copies.
         Writer RELIABLE so a reliable reader (e.g. a recorder) could match;
         the service reader is BEST_EFFORT: a repaired old frame is worth
         nothing to the mapper, the next one is 83 ms away. KEEP_LAST 2: the
         frame being processed plus the next; deeper history only costs 4.3 MB
         of shared memory per slot. Deadline 100 ms = just over one camera
         period (83 ms): a missed or stalled camera shows within two frames. -->
    <data_writer profile_name="camera_image_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </period>
        </deadline>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="camera_image_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </period>
        </deadline>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- calibration: the camera rig, published once (or on change). RELIABLE,
         TRANSIENT_LOCAL, KEEP_LAST 1 on both sides: a service started late
         gets the whole rig at once from the writer's history. No deadline:
         it is not periodic. -->
    <data_writer profile_name="calibration_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="calibration_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- map: the latest probabilistic vector map, 10 Hz. RELIABLE,
         TRANSIENT_LOCAL, KEEP_LAST 1: a late-joining predictor or viewer gets
         the current map at once instead of waiting for the next one; only the
         newest map matters, so depth 1. Deadline 250 ms: the mapper is the
         heaviest stage and may run below 10 Hz on a loaded machine; 2.5
         periods flags a stalled mapper without counting normal jitter (the
         predictor judges map age from the stamps, not from this counter). -->
    <data_writer profile_name="map_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="map_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ego_state, tracks, predictions: 10 Hz state streams. RELIABLE so a
         sample lost on a busy host is repaired (it is small and the next one
         does not replace all of it for a predictor keeping 2 s of history),
         KEEP_LAST 1 so a repair never delays the newest sample behind a queue,
         VOLATILE because a past state is useless to a late joiner. Deadline
         150 ms = 1.5 periods: one late cycle is tolerated, a missed one is
         counted. -->
    <data_writer profile_name="ego_state_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>150000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="ego_state_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>150000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="tracks_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>150000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="tracks_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>150000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="predictions_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>150000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="predictions_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>150000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- health: 1 Hz from every service onto one unkeyed topic. The writer
         keeps its latest report TRANSIENT_LOCAL, so a monitor started late
         sees each service's state at once. The reader keeps 10: the services
         share one instance, and depth 1 would let one service's report
         overwrite another's before it is taken. Deadline 3 s = 3 periods:
         tolerant of a busy second, still flags a silent service quickly. -->
    <data_writer profile_name="health_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <deadline>
          <period>
            <sec>3</sec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="health_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <deadline>
          <period>
            <sec>3</sec>
          </period>
        </deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>3</sec>
          </lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
