<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- The package is named "mapunc" (not "mapunc_msgs"): rosidl names a type
     <package>::msg::dds_::<Type>_ on DDS, and mapunc's services publish
     mapunc::msg::dds_::<Type>_ under `dds.naming: ros2`. -->
<package format="3">
  <name>mapunc</name>
  <version>0.1.0</version>
  <description>mapunc message definitions for ROS 2: the IDL contracts of idl/ field for field
    (topics rt/mapunc/map, rt/mapunc/predictions, ... when the services run with dds.naming: ros2).</description>
  <maintainer email="mapunc@example.invalid">mapunc</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
