# A ROS 2 interface package (colcon build --packages-select swarm_msgs), not part
# of swarm-dds's own build: the .msg files are generated from idl/swarm.idl by
# scripts/ros2_msgs.py, and ctest ros2.msgs checks that they still match it.
cmake_minimum_required(VERSION 3.8)
project(swarm_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
file(GLOB messages RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${messages})
ament_export_dependencies(rosidl_default_runtime)
ament_package()
