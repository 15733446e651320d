rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 4888201005
  starting_time:
    nanoseconds_since_epoch: 1797295441800988677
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
  - 000001_plan_0001-860a23db.mcap
  - 000002_plan_route_000001.mcap
  - 000003_dispatch_000001.mcap
  - 000004_dispatch_000002.mcap
  - 000005_plan_0002-dc08561a.mcap
  - 000006_plan_route_000002.mcap
  - 000007_dispatch_000003.mcap
  - 000008_plan_0003-a04507d9.mcap
  - 000009_plan_0004-2cb1f118.mcap
  - 000010_dispatch_000004.mcap
  - 000011_plan_0005-04623497.mcap
  - 000012_plan_0006-2b2da460.mcap
  - 000013_plan_route_000003.mcap
  - 000014_dispatch_000005.mcap
  files:
  - path: 000000_session.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295441644794529
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000001_plan_0001-860a23db.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295441800988677
    duration:
      nanoseconds: 1104040950
    message_count: 2
  - path: 000002_plan_route_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295442833726228
    duration:
      nanoseconds: 78902460
    message_count: 2
  - path: 000003_dispatch_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295443931866894
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000004_dispatch_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295443939984595
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000005_plan_0002-dc08561a.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295441800988677
    duration:
      nanoseconds: 2231070562
    message_count: 2
  - path: 000006_plan_route_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295443949809308
    duration:
      nanoseconds: 92169854
    message_count: 2
  - path: 000007_dispatch_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295444052710849
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000008_plan_0003-a04507d9.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295441800988677
    duration:
      nanoseconds: 2652159004
    message_count: 3
  - path: 000009_plan_0004-2cb1f118.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295441800988677
    duration:
      nanoseconds: 3759630600
    message_count: 3
  - path: 000010_dispatch_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295445571780768
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000011_plan_0005-04623497.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295444059972844
    duration:
      nanoseconds: 2389207895
    message_count: 3
  - path: 000012_plan_0006-2b2da460.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295444059972844
    duration:
      nanoseconds: 2610276356
    message_count: 3
  - path: 000013_plan_route_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295446461674461
    duration:
      nanoseconds: 217591244
    message_count: 2
  - path: 000014_dispatch_000005.mcap
    starting_time:
      nanoseconds_since_epoch: 1797295446689189682
    duration:
      nanoseconds: 0
    message_count: 1
  custom_data:
    ambush_planner.node: /ambush_planner
    ambush_planner.closed: clean
    ambush_planner.started_ns: '1797295441644794529'
    ambush_planner.ended_ns: '1797295446707718686'
  ros_distro: ''
