# A solved ambush game: BLUE's randomized route (a distribution over paths)
# and RED's optimal ambush strategy. What RED may learn; never a realization.
std_msgs/Header header
string plan_id                   # unique id of this plan; DispatchRoute names it
float64 game_value               # the value: probability (expected reward) that an ambush anywhere catches BLUE
float64 guaranteed_value         # the exposure evaluator's bound on an ambush anywhere (game_value is this bound)
float64 certificate_gap          # upper - lower bound of the duality certificate (<= 1e-7 when optimal)
uint32 num_ambushes              # k, the number of ambush teams RED places
float64 ambush_radius            # reach R of each ambush, metres
WeightedRoute[] routes           # BLUE's mixed strategy
AmbushSite[] ambush_strategy     # RED's mixed strategy (sites with probability > 0)
uint32 num_vertices              # size of the sampled graph
uint32 num_edges
uint32 num_ambush_sites
float64 solve_time               # seconds spent building and solving
float64 expected_length          # BLUE's expected route length, metres
float64 shortest_length          # the shortest start-goal path on the graph, metres
float64 max_length_ratio         # the budget: expected_length <= this x shortest_length; 0: none
