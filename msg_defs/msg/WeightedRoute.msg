# One route of BLUE's mixed strategy: a path from start to goal and the
# probability with which it is dispatched.
float64 probability      # in (0, 1]; the routes of a distribution sum to 1
nav_msgs/Path path       # poses in the map frame, metres
