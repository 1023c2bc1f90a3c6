<?xml version="1.0" encoding="UTF-8"?>
<!-- smcpc's default Fast DDS participant profile: UDPv4 on 127.0.0.1 only,
     no shared memory and no other interface, so that Fast DDS processes stay
     on loopback and meet Cyclone DDS processes confined the same way
     (config/dds/cyclonedds-loopback.xml). Loaded automatically unless
     FASTRTPS_DEFAULT_PROFILES_FILE is set. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>smcpc_udp_loopback</transport_id>
      <type>UDPv4</type>
      <!-- Larger socket buffers than the default: a burst of samples must
           not overflow the receiver and fall back on repair by heartbeat. -->
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="smcpc_loopback" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>smcpc_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
