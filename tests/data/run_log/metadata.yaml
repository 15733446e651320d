rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 13959012787
  starting_time:
    nanoseconds_since_epoch: 1797754825537737100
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
  - 000001_plan_0001-4e5aecd1.mcap
  - 000002_plan_route_000001.mcap
  - 000003_dispatch_000001.mcap
  - 000004_dispatch_000002.mcap
  - 000005_plan_0002-2afbc801.mcap
  - 000006_plan_route_000002.mcap
  - 000007_dispatch_000003.mcap
  - 000008_dispatch_000004.mcap
  - 000009_mission_mission-0001_000001.mcap
  - 000010_plan_0003-1b4ec341.mcap
  - 000011_dispatch_000005.mcap
  - 000012_mission_mission-0001_000002.mcap
  - 000013_plan_0004-860a9abb.mcap
  - 000014_dispatch_000006.mcap
  - 000015_mission_mission-0001_000003.mcap
  - 000016_mission_mission-0001_000004.mcap
  - 000017_plan_0005-d20e29a8.mcap
  - 000018_plan_route_000003.mcap
  - 000019_dispatch_000007.mcap
  files:
  - path: 000000_session.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754825303962663
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000001_plan_0001-4e5aecd1.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754825537737100
    duration:
      nanoseconds: 1140947204
    message_count: 2
  - path: 000002_plan_route_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754826541882211
    duration:
      nanoseconds: 151201739
    message_count: 2
  - path: 000003_dispatch_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754827714462100
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000004_dispatch_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754827737935881
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000005_plan_0002-2afbc801.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754825537737100
    duration:
      nanoseconds: 2341562889
    message_count: 2
  - path: 000006_plan_route_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754827750378790
    duration:
      nanoseconds: 136625098
    message_count: 2
  - path: 000007_dispatch_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754827900075657
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000008_dispatch_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754828915501654
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000009_mission_mission-0001_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754829215485672
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000010_plan_0003-1b4ec341.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754825537737100
    duration:
      nanoseconds: 3787069908
    message_count: 2
  - path: 000011_dispatch_000005.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754829333589256
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000012_mission_mission-0001_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754829348847027
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000013_plan_0004-860a9abb.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754825537737100
    duration:
      nanoseconds: 5960326887
    message_count: 3
  - path: 000014_dispatch_000006.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754831500705695
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000015_mission_mission-0001_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754831509937250
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000016_mission_mission-0001_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754832517990541
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000017_plan_0005-d20e29a8.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754831448846155
    duration:
      nanoseconds: 8018242329
    message_count: 3
  - path: 000018_plan_route_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754832548567077
    duration:
      nanoseconds: 6931825575
    message_count: 2
  - path: 000019_dispatch_000007.mcap
    starting_time:
      nanoseconds_since_epoch: 1797754839496749887
    duration:
      nanoseconds: 0
    message_count: 1
  custom_data:
    ambush_planner.node: /ambush_planner
    ambush_planner.closed: clean
    ambush_planner.started_ns: '1797754825303962663'
    ambush_planner.ended_ns: '1797754839536843355'
  ros_distro: ''
