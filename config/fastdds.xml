<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The Fast DDS profile of pose_tools' node processes (see pose_tools/nodes/dds_profile.py).
  Fast DDS' default transports, shared memory and UDPv4, with a 16 MiB shared-memory segment
  instead of 512 KiB: a message larger than the free part of the sender's segment (a
  project_points answer of 100,000 points is 2.6 MB) goes out in pieces as the reader frees
  them, 15-20 ms later. ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_STATIC_PEERS still apply:
  rmw_fastrtps sets discovery on top of any profile (for LOCALHOST it adds its own transports
  and sends discovery to 127.0.0.1 only).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pose_tools_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>pose_tools_udpv4</transport_id>
      <type>UDPv4</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="pose_tools" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>pose_tools_shm</transport_id>
        <transport_id>pose_tools_udpv4</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
