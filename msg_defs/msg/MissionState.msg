# The vehicle's mission, latched on ~/mission_state: what it drives to and how it goes.
uint8 IDLE=0          # no mission yet
uint8 PLANNING=1      # the first route is being planned
uint8 DRIVING=2       # a route is on ~/dispatched_path; replans follow map changes
uint8 SUCCEEDED=3     # the vehicle came within goal_tolerance of the goal
uint8 CANCELED=4      # cancelled with ~/cancel_mission
uint8 PREEMPTED=5     # replaced by a new goal_pose
uint8 FAILED=6        # no route could be planned to the goal (error_code, message)
std_msgs/Header header
string mission_id
uint8 state
geometry_msgs/PoseStamped goal
string plan_id        # the plan of the route the vehicle drives ('' before the first)
uint32 replans        # routes published after the first in this mission
uint16 error_code     # PlanRoute's codes (NONE unless FAILED or a replan failed)
string message
