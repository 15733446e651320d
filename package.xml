<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ambush_planner</name>
  <version>0.1.0</version>
  <description>Adversary-aware route planning: BLUE's optimal randomized route and RED's optimal ambush strategy in ambush games on networks, polygonal maps and sampled graphs (Boidot, Marzuoli, Feron).</description>
  <maintainer email="dev@ambush-planner.invalid">ambush_planner developers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS 2 packages: rclpy and the interfaces the node uses. -->
  <depend>rclpy</depend>
  <depend>action_msgs</depend>
  <depend>ambush_planner_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>lifecycle_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rcl_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>

  <!-- The pure core and the run logs. Floors: the oldest versions whose APIs the code uses
       (shapely 2.1: vectorised geometry and orient_polygons). Keys ending in -pip have no
       system package; resource/rosdep.yaml defines them for rosdep (see docs/node.md). -->
  <exec_depend version_gte="1.24">python3-numpy</exec_depend>
  <exec_depend version_gte="1.11">python3-scipy</exec_depend>
  <exec_depend version_gte="1.7">python3-highspy-pip</exec_depend>
  <exec_depend version_gte="3.0">python3-networkx</exec_depend>
  <exec_depend version_gte="2.1">python3-shapely</exec_depend>
  <exec_depend version_gte="1.0">python3-contourpy</exec_depend>
  <exec_depend version_gte="3.6">python3-matplotlib</exec_depend>
  <exec_depend version_gte="9.0">python3-pil</exec_depend>
  <exec_depend version_gte="5.4">python3-yaml</exec_depend>
  <exec_depend version_gte="1.1">python3-mcap-pip</exec_depend>
  <exec_depend version_gte="0.5">python3-mcap-ros2-support-pip</exec_depend>
  <exec_depend version_gte="0.19">python3-zstandard</exec_depend>

  <test_depend version_gte="7.0">python3-pytest</test_depend>
  <test_depend version_gte="6.0">python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
