<?xml version="1.0" encoding="UTF-8"?>
<!-- smcpc's default Cyclone DDS configuration: the loopback interface with
     multicast (lo has no MULTICAST flag, so it must be forced; without it
     Cyclone falls back to unicast discovery on a few fixed ports). Loaded
     automatically unless CYCLONEDDS_URI is set. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
  </Domain>
</CycloneDDS>
