cmake_minimum_required(VERSION 3.16)
project(ambush_planner_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(action_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AmbushSite.msg"
  "msg/MissionState.msg"
  "msg/PolygonMap.msg"
  "msg/RouteDistribution.msg"
  "msg/WeightedRoute.msg"
  "srv/CancelMission.srv"
  "srv/DispatchRoute.srv"
  "srv/PlanRoute.srv"
  "action/ComputeRoute.action"
  DEPENDENCIES action_msgs builtin_interfaces geometry_msgs nav_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
