rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 17056477527
  starting_time:
    nanoseconds_since_epoch: 1798189314680325101
  message_count: 25
  topics_with_message_count:
  - topic_metadata:
      name: /map
      type: nav_msgs/msg/OccupancyGrid
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_8d348150c12913a31ee0ec170fbf25089e4745d17035792a1ba94d6f0bc0cfc7
    message_count: 4
  - topic_metadata:
      name: /ambush_planner/route_distribution
      type: ambush_planner_msgs/msg/RouteDistribution
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_58127569f34fd934d8b6f89886aab8154392570af855979e5f65663cd59f5613
    message_count: 5
  - topic_metadata:
      name: /ambush_planner/plan_route/_service_event
      type: ambush_planner_msgs/srv/PlanRoute_Event
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: ''
    message_count: 6
  - topic_metadata:
      name: /ambush_planner/dispatched_path
      type: nav_msgs/msg/Path
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b
    message_count: 7
  - topic_metadata:
      name: /reward_map
      type: nav_msgs/msg/OccupancyGrid
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_8d348150c12913a31ee0ec170fbf25089e4745d17035792a1ba94d6f0bc0cfc7
    message_count: 2
  - topic_metadata:
      name: /polygon_map
      type: ambush_planner_msgs/msg/PolygonMap
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_e0d53fb50e35897aa422ec666952826022d31d37fe02da35a96f3596508c051b
    message_count: 1
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - 000000_session.mcap
  - 000001_plan_0001-fca00994.mcap
  - 000002_plan_route_000001.mcap
  - 000003_dispatch_000001.mcap
  - 000004_dispatch_000002.mcap
  - 000005_plan_0002-5e285dfe.mcap
  - 000006_plan_route_000002.mcap
  - 000007_dispatch_000003.mcap
  - 000008_dispatch_000004.mcap
  - 000009_mission_mission-0001_000001.mcap
  - 000010_plan_0003-df97a1b2.mcap
  - 000011_dispatch_000005.mcap
  - 000012_mission_mission-0001_000002.mcap
  - 000013_plan_0004-e17d2f2c.mcap
  - 000014_dispatch_000006.mcap
  - 000015_mission_mission-0001_000003.mcap
  - 000016_mission_mission-0001_000004.mcap
  - 000017_plan_0005-fe9b8a16.mcap
  - 000018_plan_route_000003.mcap
  - 000019_dispatch_000007.mcap
  files:
  - path: 000000_session.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189312148976922
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000001_plan_0001-fca00994.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189314680325101
    duration:
      nanoseconds: 2281561516
    message_count: 2
  - path: 000002_plan_route_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189315605000670
    duration:
      nanoseconds: 1379759102
    message_count: 2
  - path: 000003_dispatch_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189318001040754
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000004_dispatch_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189318012612219
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000005_plan_0002-5e285dfe.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189314680325101
    duration:
      nanoseconds: 4529671394
    message_count: 2
  - path: 000006_plan_route_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189318019948685
    duration:
      nanoseconds: 1197087575
    message_count: 2
  - path: 000007_dispatch_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189319226247776
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000008_dispatch_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189320238196239
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000009_mission_mission-0001_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189320676216710
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000010_plan_0003-df97a1b2.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189314680325101
    duration:
      nanoseconds: 7063585856
    message_count: 2
  - path: 000011_dispatch_000005.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189321747942080
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000012_mission_mission-0001_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189321755168470
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000013_plan_0004-e17d2f2c.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189314680325101
    duration:
      nanoseconds: 11123482529
    message_count: 3
  - path: 000014_dispatch_000006.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189325805234693
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000015_mission_mission-0001_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189325812320417
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000016_mission_mission-0001_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189326817344156
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000017_plan_0005-fe9b8a16.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189325754974876
    duration:
      nanoseconds: 5961535472
    message_count: 3
  - path: 000018_plan_route_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189326891770340
    duration:
      nanoseconds: 4832231757
    message_count: 2
  - path: 000019_dispatch_000007.mcap
    starting_time:
      nanoseconds_since_epoch: 1798189331736802628
    duration:
      nanoseconds: 0
    message_count: 1
  custom_data:
    ambush_planner.node: /ambush_planner
    ambush_planner.closed: clean
    ambush_planner.started_ns: '1798189312148976922'
    ambush_planner.ended_ns: '1798189331814904060'
  ros_distro: ''
