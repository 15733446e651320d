cmake_minimum_required(VERSION 3.16)
project(ambush_planner_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AmbushSite.msg"
  "msg/PolygonMap.msg"
  "msg/RouteDistribution.msg"
  "msg/WeightedRoute.msg"
  "srv/DispatchRoute.srv"
  "srv/PlanRoute.srv"
  DEPENDENCIES geometry_msgs nav_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
