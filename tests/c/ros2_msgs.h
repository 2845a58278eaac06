/* A stand-in for the ros2_msgs.h Cyclone's idlc makes of a package's node/ros2_msgs.idl, for
 * tests/c/test_node.c: the same structs (idlc 0.10's layout of the IDL's types), the topic
 * descriptors only named (test_node.c's stand-in DDS tells them apart by address). */
#ifndef ROS2_MSGS_H
#define ROS2_MSGS_H

#include "dds/dds.h"

typedef struct builtin_interfaces_msg_dds__Time_ {
    int32_t sec;
    uint32_t nanosec;
} builtin_interfaces_msg_dds__Time_;

typedef struct std_msgs_msg_dds__Header_ {
    struct builtin_interfaces_msg_dds__Time_ stamp;
    char *frame_id;
} std_msgs_msg_dds__Header_;

typedef struct geometry_msgs_msg_dds__Vector3_ { double x, y, z; } geometry_msgs_msg_dds__Vector3_;
typedef struct geometry_msgs_msg_dds__Point_ { double x, y, z; } geometry_msgs_msg_dds__Point_;
typedef struct geometry_msgs_msg_dds__Quaternion_ { double x, y, z, w; } geometry_msgs_msg_dds__Quaternion_;

typedef struct geometry_msgs_msg_dds__Pose_ {
    struct geometry_msgs_msg_dds__Point_ position;
    struct geometry_msgs_msg_dds__Quaternion_ orientation;
} geometry_msgs_msg_dds__Pose_;

typedef struct geometry_msgs_msg_dds__PoseStamped_ {
    struct std_msgs_msg_dds__Header_ header;
    struct geometry_msgs_msg_dds__Pose_ pose;
} geometry_msgs_msg_dds__PoseStamped_;

typedef struct geometry_msgs_msg_dds__PoseWithCovariance_ {
    struct geometry_msgs_msg_dds__Pose_ pose;
    double covariance[36];
} geometry_msgs_msg_dds__PoseWithCovariance_;

typedef struct geometry_msgs_msg_dds__Twist_ {
    struct geometry_msgs_msg_dds__Vector3_ linear;
    struct geometry_msgs_msg_dds__Vector3_ angular;
} geometry_msgs_msg_dds__Twist_;

typedef struct geometry_msgs_msg_dds__TwistWithCovariance_ {
    struct geometry_msgs_msg_dds__Twist_ twist;
    double covariance[36];
} geometry_msgs_msg_dds__TwistWithCovariance_;

typedef struct nav_msgs_msg_dds__Odometry_ {
    struct std_msgs_msg_dds__Header_ header;
    char *child_frame_id;
    struct geometry_msgs_msg_dds__PoseWithCovariance_ pose;
    struct geometry_msgs_msg_dds__TwistWithCovariance_ twist;
} nav_msgs_msg_dds__Odometry_;

typedef struct dds_sequence_geometry_msgs_msg_dds__PoseStamped_ {
    uint32_t _maximum;
    uint32_t _length;
    struct geometry_msgs_msg_dds__PoseStamped_ *_buffer;
    bool _release;
} dds_sequence_geometry_msgs_msg_dds__PoseStamped_;

typedef struct nav_msgs_msg_dds__Path_ {
    struct std_msgs_msg_dds__Header_ header;
    dds_sequence_geometry_msgs_msg_dds__PoseStamped_ poses;
} nav_msgs_msg_dds__Path_;

typedef struct mrsgen_msgs_msg_dds__RangeBearing_ {
    struct std_msgs_msg_dds__Header_ header;
    double range;
    double bearing;
    double elevation;
} mrsgen_msgs_msg_dds__RangeBearing_;

typedef struct dds_sequence_int32 {
    uint32_t _maximum;
    uint32_t _length;
    int32_t *_buffer;
    bool _release;
} dds_sequence_int32;

typedef struct dds_sequence_bool {
    uint32_t _maximum;
    uint32_t _length;
    bool *_buffer;
    bool _release;
} dds_sequence_bool;

typedef struct mrsgen_msgs_msg_dds__StationDiagnostics_ {
    struct std_msgs_msg_dds__Header_ header;
    uint32_t sample;
    int32_t control_status;
    int32_t prepare_status;
    dds_sequence_int32 estimator_status;
    dds_sequence_bool lost;
    uint32_t replans;
    uint32_t control_failures;
    uint32_t estimator_failures;
    uint32_t capped_samples;
    uint32_t deadline_misses;
    double step_ms;
    double prepare_ms;
    double work_ms;
    double latency_ms;
    double wait_ms;
} mrsgen_msgs_msg_dds__StationDiagnostics_;

extern const dds_topic_descriptor_t geometry_msgs_msg_dds__Twist__desc;
extern const dds_topic_descriptor_t nav_msgs_msg_dds__Odometry__desc;
extern const dds_topic_descriptor_t nav_msgs_msg_dds__Path__desc;
extern const dds_topic_descriptor_t mrsgen_msgs_msg_dds__RangeBearing__desc;
extern const dds_topic_descriptor_t mrsgen_msgs_msg_dds__StationDiagnostics__desc;

#endif
