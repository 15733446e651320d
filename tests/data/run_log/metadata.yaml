rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 8268343067
  starting_time:
    nanoseconds_since_epoch: 1797297173653224774
  message_count: 27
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
      type_description_hash: RIHS01_37cfa8e853c3d137a45f6cf702b53bdd336fc1a44ccb1f7e082cbe64e6a3374d
    message_count: 6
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
    message_count: 5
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
    message_count: 4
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
    message_count: 2
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - 000000_session.mcap
  - 000001_plan_0001-9042bbf8.mcap
  - 000002_plan_route_000001.mcap
  - 000003_dispatch_000001.mcap
  - 000004_dispatch_000002.mcap
  - 000005_plan_0002-a707d73d.mcap
  - 000006_plan_route_000002.mcap
  - 000007_dispatch_000003.mcap
  - 000008_plan_0003-fbdcfbc1.mcap
  - 000009_plan_0004-889404ef.mcap
  - 000010_dispatch_000004.mcap
  - 000011_plan_0005-18ae60d7.mcap
  - 000012_plan_0006-b59e8162.mcap
  - 000013_plan_route_000003.mcap
  - 000014_dispatch_000005.mcap
  files:
  - path: 000000_session.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297170980525804
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000001_plan_0001-9042bbf8.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297173653224774
    duration:
      nanoseconds: 1033959924
    message_count: 2
  - path: 000002_plan_route_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297174529059465
    duration:
      nanoseconds: 162052165
    message_count: 2
  - path: 000003_dispatch_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297175715066854
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000004_dispatch_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297175731240549
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000005_plan_0002-a707d73d.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297173653224774
    duration:
      nanoseconds: 2374221966
    message_count: 2
  - path: 000006_plan_route_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297175742144525
    duration:
      nanoseconds: 296042881
    message_count: 2
  - path: 000007_dispatch_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297176057751013
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000008_plan_0003-fbdcfbc1.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297173653224774
    duration:
      nanoseconds: 3066449592
    message_count: 3
  - path: 000009_plan_0004-889404ef.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297173653224774
    duration:
      nanoseconds: 4434736657
    message_count: 3
  - path: 000010_dispatch_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297178094532711
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000011_plan_0005-18ae60d7.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297176080849505
    duration:
      nanoseconds: 4788307480
    message_count: 3
  - path: 000012_plan_0006-b59e8162.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297176080849505
    duration:
      nanoseconds: 5776055032
    message_count: 3
  - path: 000013_plan_route_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297180886674286
    duration:
      nanoseconds: 972195633
    message_count: 2
  - path: 000014_dispatch_000005.mcap
    starting_time:
      nanoseconds_since_epoch: 1797297181921567841
    duration:
      nanoseconds: 0
    message_count: 1
  custom_data:
    ambush_planner.node: /ambush_planner
    ambush_planner.closed: clean
    ambush_planner.started_ns: '1797297170980525804'
    ambush_planner.ended_ns: '1797297181988979162'
  ros_distro: ''
