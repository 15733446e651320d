# One site of RED's mixed strategy (where the ambusher may wait).
geometry_msgs/Point position  # centre of the reach zone, map frame, metres (z = 0)
float64 radius                # reach R of the ambush, metres
float64 reward                # alpha: RED's gain if BLUE passes within R
float64 probability           # RED's probability of ambushing here
