<?xml version="1.0" encoding="UTF-8"?>
<!--
  mapunc DDS profiles for one machine: tools, tests and the demo.

  Traffic stays on this host: shared memory (and, for the bounded mapunc types,
  Fast DDS data-sharing, which needs no transport at all) plus UDPv4 on
  127.0.0.1 only. Discovery is unicast to 127.0.0.1 (initial peers), since `lo`
  has no MULTICAST flag and nothing may leak onto other interfaces.

  Code picks QoS by role: topic role R (dds/topic_registry.cpp) uses the
  data_writer profile "R_writer" and the data_reader profile "R_reader".
  Everything is tuned for a 10 Hz pipeline (cameras ~12 Hz). Reasoning is
  given beside each profile and in docs/dds.md.

  Liveliness: every writer offers AUTOMATIC liveliness with a 2 s lease
  (asserted every 0.5 s by its participant) and every reader requests 3 s, so
  a crashed or cut-off writer shows as a liveliness change (counted per reader)
  within about 2 s, before the participant lease ends. A reader only tracks
  liveliness with a finite requested lease; a writer of another stack must
  then offer a lease of at most 3 s to match (it must match reliability and
  durability anyway).

  Not used anywhere: lifespan. Depth-1 histories plus deadlines already bound
  staleness, and lifespan compares the writer's clock with the reader's, which
  only holds with synchronised clocks.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Shared memory between processes for samples that do not go by
           data-sharing. 8 MiB segments hold the largest mapunc sample
           (a 4.3 MB camera image) should data-sharing be unavailable; the
           default 512 KiB would silently drop it. -->
      <transport_descriptor>
        <transport_id>mapunc_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
      </transport_descriptor>
      <!-- UDP on loopback only: discovery and anything SHM cannot carry.
           maxInitialPeersRange 32: every participant on the host (services,
           tools, recorders) is reached by unicast discovery; the default 4
           would leave the fifth and later participants of a domain unseen by
           one another. -->
      <transport_descriptor>
        <transport_id>mapunc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <!-- The same for a participant off shared memory (mapunc_localhost_udp):
           every camera frame then reaches it by UDP, six ~200 KB JPEGs in one
           burst at 12 Hz. The default 208 KiB receive buffer dropped most of
           them (the soak observer saw 7 of 12 Hz and lost a reliable ego
           state to the congestion); 4 MiB (net.core.rmem_max here; the
           kernel caps a larger request silently) holds several bursts. -->
      <transport_descriptor>
        <transport_id>mapunc_udp_loopback_large</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mapunc_localhost">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>mapunc_shm</transport_id>
          <transport_id>mapunc_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A crashed peer is noticed within 5 s (default 20 s): 50
                 periods at 10 Hz is already long for a vehicle pipeline. -->
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- mapunc_localhost without shared memory: for a participant that
         watches processes it kills (the observer of `mapunc soak`). A peer
         SIGKILLed while holding a lock in shared memory it shares with us (a
         SHM transport port it was pushing to, or our data-sharing reader's
         notification segment it was signalling) leaves it locked, and Fast
         DDS 2.9 aborts our process when it next waits on it (boost
         interprocess "owner died without unlocking?"): seen in soak tests,
         the observer died at the mapper's kill. With this profile the
         participant's endpoints are kept off data-sharing as well
         (dds/participant.cpp), so it holds no interprocess lock at all. -->
    <participant profile_name="mapunc_localhost_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>mapunc_udp_loopback_large</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A crashed peer is noticed within 5 s (default 20 s): 50
                 periods at 10 Hz is already long for a vehicle pipeline. -->
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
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
