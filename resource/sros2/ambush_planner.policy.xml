<?xml version="1.0" encoding="UTF-8"?>
<!--
  SROS2 access-control policy for a CIT-vehicle stack with ambush_planner (sros2 policy
  format 0.2.0). Only the vehicle's enclave may call ~/dispatch (and ~/get_plan and the
  ~/compute_route action, which also return a realization), read ~/dispatched_path and start
  or cancel missions (goal_pose, ~/cancel_mission): the realized route stays between the
  planner and the vehicle. The route distribution and the mission state (what RED may learn
  anyway) are readable by the operator console.

  Turn it into signed permissions for each enclave:
    ros2 security create_keystore keystore
    for e in /cit/ambush_planner /cit/vehicle /cit/operator /cit/map_server \
             /cit/lifecycle_manager; do
      ros2 security create_enclave keystore $e
      ros2 security create_permission keystore $e resource/sros2/ambush_planner.policy.xml
    done
  and run with ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce
  ROS_SECURITY_KEYSTORE=keystore and "ros2 run ... -\-ros-args -\-enclave /cit/<name>".
-->
<policy version="0.2.0">
  <enclaves>
    <!-- The planner: receives maps, serves plans, replies to dispatches. -->
    <enclave path="/cit/ambush_planner">
      <profiles>
        <profile ns="/" node="ambush_planner">
          <topics subscribe="ALLOW">
            <topic>map</topic>
            <topic>polygon_map</topic>
            <topic>reward_map</topic>
            <topic>vehicle_pose</topic>
            <topic>goal_pose</topic>
            <topic>parameter_events</topic>
          </topics>
          <topics publish="ALLOW">
            <topic>~/route_distribution</topic>
            <topic>~/dispatched_path</topic>
            <topic>~/markers</topic>
            <topic>~/mission_state</topic>
            <topic>~/transition_event</topic>
            <topic>diagnostics</topic>
            <topic>rosout</topic>
            <topic>parameter_events</topic>
          </topics>
          <services reply="ALLOW">
            <service>~/plan_route</service>
            <service>~/dispatch</service>
            <service>~/get_plan</service>
            <service>~/cancel_mission</service>
            <service>~/describe_parameters</service>
            <service>~/get_parameter_types</service>
            <service>~/get_parameters</service>
            <service>~/list_parameters</service>
            <service>~/set_parameters</service>
            <service>~/set_parameters_atomically</service>
            <service>~/get_type_description</service>
            <service>~/change_state</service>
            <service>~/get_state</service>
            <service>~/get_available_states</service>
            <service>~/get_available_transitions</service>
            <service>~/get_transition_graph</service>
          </services>
          <actions execute="ALLOW">
            <action>~/compute_route</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <!-- The vehicle: the only one that may draw and read the realized route. -->
    <enclave path="/cit/vehicle">
      <profiles>
        <profile ns="/" node="cit_vehicle">
          <services request="ALLOW">
            <service>ambush_planner/plan_route</service>
            <service>ambush_planner/dispatch</service>
            <service>ambush_planner/get_plan</service>
            <service>ambush_planner/cancel_mission</service>
          </services>
          <actions call="ALLOW">
            <action>ambush_planner/compute_route</action>
          </actions>
          <topics subscribe="ALLOW">
            <topic>ambush_planner/dispatched_path</topic>
            <topic>ambush_planner/route_distribution</topic>
            <topic>ambush_planner/mission_state</topic>
          </topics>
          <topics publish="ALLOW">
            <topic>vehicle_pose</topic>
            <topic>goal_pose</topic>
            <topic>rosout</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- The operator console: may plan and watch the distribution, never the realization;
         it may read the parameters but not set them (a seed set at run time makes the draws
         predictable). -->
    <enclave path="/cit/operator">
      <profiles>
        <profile ns="/" node="cit_operator">
          <services request="ALLOW">
            <service>ambush_planner/plan_route</service>
            <service>ambush_planner/get_parameters</service>
          </services>
          <services request="DENY">
            <service>ambush_planner/set_parameters</service>
            <service>ambush_planner/set_parameters_atomically</service>
            <service>ambush_planner/dispatch</service>
            <service>ambush_planner/get_plan</service>
            <service>ambush_planner/cancel_mission</service>
          </services>
          <actions call="DENY">
            <action>ambush_planner/compute_route</action>
          </actions>
          <topics subscribe="ALLOW">
            <topic>ambush_planner/route_distribution</topic>
            <topic>ambush_planner/markers</topic>
            <topic>ambush_planner/mission_state</topic>
            <topic>diagnostics</topic>
          </topics>
          <topics subscribe="DENY">
            <topic>ambush_planner/dispatched_path</topic>
          </topics>
          <topics publish="DENY">
            <topic>goal_pose</topic>
          </topics>
          <topics publish="ALLOW">
            <topic>rosout</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- The map server: publishes the maps. -->
    <enclave path="/cit/map_server">
      <profiles>
        <profile ns="/" node="map_server">
          <topics publish="ALLOW">
            <topic>map</topic>
            <topic>reward_map</topic>
            <topic>rosout</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- A lifecycle manager: configures, activates and supervises the planner. -->
    <enclave path="/cit/lifecycle_manager">
      <profiles>
        <profile ns="/" node="lifecycle_manager">
          <services request="ALLOW">
            <service>ambush_planner/change_state</service>
            <service>ambush_planner/get_state</service>
          </services>
          <topics subscribe="ALLOW">
            <topic>ambush_planner/transition_event</topic>
            <topic>diagnostics</topic>
          </topics>
          <topics publish="ALLOW">
            <topic>rosout</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
