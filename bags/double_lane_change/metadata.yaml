rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 16000000000
  files:
  - duration:
      nanoseconds: 16000000000
    message_count: 1601
    path: double_lane_change.db3
    starting_time:
      nanoseconds_since_epoch: 1700000000000000000
  message_count: 1601
  relative_file_paths:
  - double_lane_change.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1700000000000000000
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 1601
    topic_metadata:
      name: /vehicle/accel
      offered_qos_profiles: ''
      serialization_format: cdr
      type: geometry_msgs/msg/AccelStamped
      type_description_hash: 
        RIHS01_ef1df9eabae0a708cc049a061ebcddc4e2a5f745730100ba680e086a9698b165
  version: 8
