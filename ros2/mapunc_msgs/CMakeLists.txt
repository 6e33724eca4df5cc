# ROS 2 interface package for colcon: `colcon build --base-paths ros2` in a
# sourced ROS 2 environment (Humble or later). Not part of mapunc's own build.
# The project name is the package name, "mapunc", so the generated DDS types
# are mapunc::msg::dds_::<Type>_ (see package.xml).
cmake_minimum_required(VERSION 3.8)
project(mapunc)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

# In the order of idl/ (common, camera, state, map, prediction, health).
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/MessageHeader.msg"
  "msg/Vector3.msg"
  "msg/Quaternion.msg"
  "msg/Pose.msg"
  "msg/CameraCalibration.msg"
  "msg/CameraRig.msg"
  "msg/CameraImage.msg"
  "msg/EgoState.msg"
  "msg/TrackedObject.msg"
  "msg/TrackedObjects.msg"
  "msg/MapVertex.msg"
  "msg/MapElement.msg"
  "msg/ProbVectorMap.msg"
  "msg/TrajectoryPoint.msg"
  "msg/TrajectoryMode.msg"
  "msg/AgentPrediction.msg"
  "msg/PredictedTrajectories.msg"
  "msg/RejectionCount.msg"
  "msg/InputRate.msg"
  "msg/ServiceHealth.msg"
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
