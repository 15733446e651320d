rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 16679351606
  starting_time:
    nanoseconds_since_epoch: 1798200345696761846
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
  - 000001_plan_0001-57b20e48.mcap
  - 000002_plan_route_000001.mcap
  - 000003_dispatch_000001.mcap
  - 000004_dispatch_000002.mcap
  - 000005_plan_0002-ba47733e.mcap
  - 000006_plan_route_000002.mcap
  - 000007_dispatch_000003.mcap
  - 000008_dispatch_000004.mcap
  - 000009_mission_mission-0001_000001.mcap
  - 000010_plan_0003-096d7441.mcap
  - 000011_dispatch_000005.mcap
  - 000012_mission_mission-0001_000002.mcap
  - 000013_plan_0004-31322be9.mcap
  - 000014_dispatch_000006.mcap
  - 000015_mission_mission-0001_000003.mcap
  - 000016_mission_mission-0001_000004.mcap
  - 000017_plan_0005-c0737fab.mcap
  - 000018_plan_route_000003.mcap
  - 000019_dispatch_000007.mcap
  files:
  - path: 000000_session.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200345532453498
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000001_plan_0001-57b20e48.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200345696761846
    duration:
      nanoseconds: 2423908821
    message_count: 2
  - path: 000002_plan_route_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200346699295598
    duration:
      nanoseconds: 1429790344
    message_count: 2
  - path: 000003_dispatch_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200349140012822
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000004_dispatch_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200349150435791
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000005_plan_0002-ba47733e.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200345696761846
    duration:
      nanoseconds: 4837754326
    message_count: 2
  - path: 000006_plan_route_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200349157055961
    duration:
      nanoseconds: 1384507182
    message_count: 2
  - path: 000007_dispatch_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200350548538937
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000008_dispatch_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200351557445952
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000009_mission_mission-0001_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200352572577794
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000010_plan_0003-096d7441.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200345696761846
    duration:
      nanoseconds: 8161072001
    message_count: 2
  - path: 000011_dispatch_000005.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200353861302605
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000012_mission_mission-0001_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200353868446011
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000013_plan_0004-31322be9.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200345696761846
    duration:
      nanoseconds: 11089349898
    message_count: 3
  - path: 000014_dispatch_000006.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200356787829333
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000015_mission_mission-0001_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200356798303986
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000016_mission_mission-0001_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200357801160647
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000017_plan_0005-c0737fab.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200356741350554
    duration:
      nanoseconds: 5616065623
    message_count: 3
  - path: 000018_plan_route_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200357815789592
    duration:
      nanoseconds: 4550253068
    message_count: 2
  - path: 000019_dispatch_000007.mcap
    starting_time:
      nanoseconds_since_epoch: 1798200362376113452
    duration:
      nanoseconds: 0
    message_count: 1
  custom_data:
    ambush_planner.node: /ambush_planner
    ambush_planner.closed: clean
    ambush_planner.started_ns: '1798200345532453498'
    ambush_planner.ended_ns: '1798200362463697758'
  ros_distro: ''
