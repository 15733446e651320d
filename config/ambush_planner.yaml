# ambush_planner_node parameters, with their defaults (generated from
# ambush_planner/ros/parameters.py). Start the node with them:
#   ros2 run ambush_planner ambush_planner_node --ros-args --params-file \
#     $(ros2 pkg prefix ambush_planner)/share/ambush_planner/config/ambush_planner.yaml
/**:
  ros__parameters:
    # RED reach R (m): BLUE is caught passing within R of an ambush
    ambush_radius: 5.0
    # k: ambushes RED sets at distinct sites
    num_ambushes: 1
    # graph builder: grid (8-connected), prm (PRM*), rrg (RRG) or lattice (forward maneuvers of turning radius >= min_turning_radius)
    graph_type: 'grid'
    # grid step (m); 0 = R / 3
    graph_spacing: 0.0
    # lattice graph: the vehicle's minimum turning radius M (m); every route has curvature <= 1/M; 0 = R
    min_turning_radius: 0.0
    # PRM*/RRG samples
    num_samples: 1000
    # ambush-site lattice step (m); 0 = R / 3
    ambush_spacing: 0.0
    # capture rule: segment (faithful) or nodes (the paper's rule)
    capture: 'segment'
    # no reward within this distance (m) of start and goal; -1 = 2 R
    safe_radius: -1.0
    # RED's sites C_ik on the gaps between obstacles; auto = on for polygon maps, off for occupancy grids
    gap_sites: 'auto'
    # graph vertices on the obstacles' offset curves at 2R multiples; auto = on for polygon maps, off for grids
    offset_vertices: 'auto'
    # rounds of RED site generation where the routes are exposed; -1 = 16 for polygon maps, 0 for grids
    site_rounds: -1
    # grow reach zones by the site spacing / sqrt(2), so that the LP value bounds an ambush anywhere on the map (k = 1); auto = on for occupancy grids, off for polygon maps
    robust: 'auto'
    # keep BLUE's expected route length within this multiple of the shortest path (>= 1); 0 = no budget
    max_length_ratio: 0.0
    # shortcut and chamfer every route inside the free space without entering any ambush zone more often; kept when the value against an ambush anywhere does not rise
    smoothing: true
    # hand out the continuous game's routes where they apply (a polygon map at its segments; between poses, grids up to 4M cells) and their guarantee is no higher than the LP's: no LP when they are proven optimal
    exact_routes: true
    # obstacles are inflated by this radius (m)
    vehicle_radius: 0.0
    # occupancy value (0..100) from which a cell is an obstacle
    occupied_threshold: 65
    # treat unknown (-1) cells as obstacles
    unknown_is_occupied: true
    # seed of graph sampling and route draws; -1 = OS entropy
    seed: -1
    # replan the running mission from the vehicle's pose when the map or the reward map changes
    replan_on_map_update: true
    # a mission ends when the vehicle is this close (m) to its goal
    goal_tolerance: 1.0
    # topic of the vehicle's pose (geometry_msgs/PoseWithCovarianceStamped, map_frame) (read-only)
    vehicle_pose_topic: 'vehicle_pose'
    # directory of the MCAP run logs; empty = off (read-only)
    log_dir: '~/.ros/ambush_planner/logs'
    # seconds a plan may take: the solve stops at 3/4 of it with the best routes found and their guarantee (certificate_gap > 0); TIMEOUT if no solver round ends
    solver_time_limit: 60.0
    # frame of maps, poses and paths (read-only)
    map_frame: 'map'
    # maps with more cells are rejected
    max_map_cells: 16000000
    # configure and activate at start-up (false: wait for a lifecycle manager) (read-only)
    autostart: true
