rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 6010506443
  starting_time:
    nanoseconds_since_epoch: 1797293949899381082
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
  - 000001_plan_0001-01f5c12c.mcap
  - 000002_plan_route_000001.mcap
  - 000003_dispatch_000001.mcap
  - 000004_dispatch_000002.mcap
  - 000005_plan_0002-93914e2d.mcap
  - 000006_plan_route_000002.mcap
  - 000007_dispatch_000003.mcap
  - 000008_plan_0003-f214487c.mcap
  - 000009_plan_0004-dc0d5a57.mcap
  - 000010_dispatch_000004.mcap
  - 000011_plan_0005-fa6ec6df.mcap
  - 000012_plan_0006-d242d382.mcap
  - 000013_plan_route_000003.mcap
  - 000014_dispatch_000005.mcap
  files:
  - path: 000000_session.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293947108683868
    duration:
      nanoseconds: 0
    message_count: 0
  - path: 000001_plan_0001-01f5c12c.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293949899381082
    duration:
      nanoseconds: 990374087
    message_count: 2
  - path: 000002_plan_route_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293950808661553
    duration:
      nanoseconds: 89900227
    message_count: 2
  - path: 000003_dispatch_000001.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293951934828560
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000004_dispatch_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293951947898033
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000005_plan_0002-93914e2d.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293949899381082
    duration:
      nanoseconds: 2139885634
    message_count: 2
  - path: 000006_plan_route_000002.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293951956799718
    duration:
      nanoseconds: 93587553
    message_count: 2
  - path: 000007_dispatch_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293952074002874
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000008_plan_0003-f214487c.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293949899381082
    duration:
      nanoseconds: 2563403799
    message_count: 3
  - path: 000009_plan_0004-dc0d5a57.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293949899381082
    duration:
      nanoseconds: 3675765287
    message_count: 3
  - path: 000010_dispatch_000004.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293953582008808
    duration:
      nanoseconds: 0
    message_count: 1
  - path: 000011_plan_0005-fa6ec6df.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293952123405147
    duration:
      nanoseconds: 3491789959
    message_count: 3
  - path: 000012_plan_0006-d242d382.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293952123405147
    duration:
      nanoseconds: 3759976034
    message_count: 3
  - path: 000013_plan_route_000003.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293955630530560
    duration:
      nanoseconds: 258664346
    message_count: 2
  - path: 000014_dispatch_000005.mcap
    starting_time:
      nanoseconds_since_epoch: 1797293955909887525
    duration:
      nanoseconds: 0
    message_count: 1
  custom_data:
    ambush_planner.node: /ambush_planner
    ambush_planner.closed: clean
    ambush_planner.started_ns: '1797293947108683868'
    ambush_planner.ended_ns: '1797293955937613697'
  ros_distro: ''
