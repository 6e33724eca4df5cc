<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only, the counterpart of configs/dds/localhost.xml:
     the lo interface, no multicast, unicast discovery of the peers on
     127.0.0.1 (participant indices 0..31, as Fast DDS's maxInitialPeersRange). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
