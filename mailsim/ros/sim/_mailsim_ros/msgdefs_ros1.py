"""Every message type of the simulated ROS 1 (Noetic), as its .msg text.

Written by ``python -m mailsim.ros.msggen`` from rosbags' ros1_noetic typestore: do not edit.

A type's text is a line per constant, ``TYPE NAME=VALUE``, then a line per field, ``TYPE NAME``, the types as
genpy's ``_slot_types`` have them (``time``, ``std_msgs/Header``, ``float64[36]``, ``uint8[]``).
``_mailsim_ros.message`` makes the classes.
"""

DEFINITIONS = {
    "actionlib_msgs/GoalID": "time stamp\nstring id",
    "actionlib_msgs/GoalStatus": (
        "uint8 PENDING=0\n"
        "uint8 ACTIVE=1\n"
        "uint8 PREEMPTED=2\n"
        "uint8 SUCCEEDED=3\n"
        "uint8 ABORTED=4\n"
        "uint8 REJECTED=5\n"
        "uint8 PREEMPTING=6\n"
        "uint8 RECALLING=7\n"
        "uint8 RECALLED=8\n"
        "uint8 LOST=9\n"
        "actionlib_msgs/GoalID goal_id\n"
        "uint8 status\n"
        "string text"
    ),
    "geometry_msgs/Accel": "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
    "geometry_msgs/AccelStamped": "std_msgs/Header header\ngeometry_msgs/Accel accel",
    "geometry_msgs/AccelWithCovariance": "geometry_msgs/Accel accel\nfloat64[36] covariance",
    "geometry_msgs/AccelWithCovarianceStamped": "std_msgs/Header header\ngeometry_msgs/AccelWithCovariance accel",
    "geometry_msgs/Inertia": (
        "float64 m\n"
        "geometry_msgs/Vector3 com\n"
        "float64 ixx\n"
        "float64 ixy\n"
        "float64 ixz\n"
        "float64 iyy\n"
        "float64 iyz\n"
        "float64 izz"
    ),
    "geometry_msgs/InertiaStamped": "std_msgs/Header header\ngeometry_msgs/Inertia inertia",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Point32": "float32 x\nfloat32 y\nfloat32 z",
    "geometry_msgs/PointStamped": "std_msgs/Header header\ngeometry_msgs/Point point",
    "geometry_msgs/Polygon": "geometry_msgs/Point32[] points",
    "geometry_msgs/PolygonStamped": "std_msgs/Header header\ngeometry_msgs/Polygon polygon",
    "geometry_msgs/Pose": "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
    "geometry_msgs/Pose2D": "float64 x\nfloat64 y\nfloat64 theta",
    "geometry_msgs/PoseArray": "std_msgs/Header header\ngeometry_msgs/Pose[] poses",
    "geometry_msgs/PoseStamped": "std_msgs/Header header\ngeometry_msgs/Pose pose",
    "geometry_msgs/PoseWithCovariance": "geometry_msgs/Pose pose\nfloat64[36] covariance",
    "geometry_msgs/PoseWithCovarianceStamped": "std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose",
    "geometry_msgs/Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    "geometry_msgs/QuaternionStamped": "std_msgs/Header header\ngeometry_msgs/Quaternion quaternion",
    "geometry_msgs/Transform": "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation",
    "geometry_msgs/TransformStamped": (
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform"
    ),
    "geometry_msgs/Twist": "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
    "geometry_msgs/TwistStamped": "std_msgs/Header header\ngeometry_msgs/Twist twist",
    "geometry_msgs/TwistWithCovariance": "geometry_msgs/Twist twist\nfloat64[36] covariance",
    "geometry_msgs/TwistWithCovarianceStamped": "std_msgs/Header header\ngeometry_msgs/TwistWithCovariance twist",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Vector3Stamped": "std_msgs/Header header\ngeometry_msgs/Vector3 vector",
    "geometry_msgs/Wrench": "geometry_msgs/Vector3 force\ngeometry_msgs/Vector3 torque",
    "geometry_msgs/WrenchStamped": "std_msgs/Header header\ngeometry_msgs/Wrench wrench",
    "nav_msgs/GetMapAction": (
        "nav_msgs/GetMapActionGoal action_goal\n"
        "nav_msgs/GetMapActionResult action_result\n"
        "nav_msgs/GetMapActionFeedback action_feedback"
    ),
    "nav_msgs/GetMapActionFeedback": (
        "std_msgs/Header header\nactionlib_msgs/GoalStatus status\nnav_msgs/GetMapFeedback feedback"
    ),
    "nav_msgs/GetMapActionGoal": "std_msgs/Header header\nactionlib_msgs/GoalID goal_id\nnav_msgs/GetMapGoal goal",
    "nav_msgs/GetMapActionResult": (
        "std_msgs/Header header\nactionlib_msgs/GoalStatus status\nnav_msgs/GetMapResult result"
    ),
    "nav_msgs/GetMapFeedback": "",
    "nav_msgs/GetMapGoal": "",
    "nav_msgs/GetMapResult": "nav_msgs/OccupancyGrid map",
    "nav_msgs/GridCells": (
        "std_msgs/Header header\nfloat32 cell_width\nfloat32 cell_height\ngeometry_msgs/Point[] cells"
    ),
    "nav_msgs/MapMetaData": (
        "time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin"
    ),
    "nav_msgs/OccupancyGrid": "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data",
    "nav_msgs/Odometry": (
        "std_msgs/Header header\n"
        "string child_frame_id\n"
        "geometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist"
    ),
    "nav_msgs/Path": "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses",
    "rosgraph_msgs/Clock": "time clock",
    "rosgraph_msgs/Log": (
        "byte DEBUG=1\n"
        "byte INFO=2\n"
        "byte WARN=4\n"
        "byte ERROR=8\n"
        "byte FATAL=16\n"
        "std_msgs/Header header\n"
        "byte level\n"
        "string name\n"
        "string msg\n"
        "string file\n"
        "string function\n"
        "uint32 line\n"
        "string[] topics"
    ),
    "rosgraph_msgs/TopicStatistics": (
        "string topic\n"
        "string node_pub\n"
        "string node_sub\n"
        "time window_start\n"
        "time window_stop\n"
        "int32 delivered_msgs\n"
        "int32 dropped_msgs\n"
        "int32 traffic\n"
        "duration period_mean\n"
        "duration period_stddev\n"
        "duration period_max\n"
        "duration stamp_age_mean\n"
        "duration stamp_age_stddev\n"
        "duration stamp_age_max"
    ),
    "sensor_msgs/BatteryState": (
        "uint8 POWER_SUPPLY_STATUS_UNKNOWN=0\n"
        "uint8 POWER_SUPPLY_STATUS_CHARGING=1\n"
        "uint8 POWER_SUPPLY_STATUS_DISCHARGING=2\n"
        "uint8 POWER_SUPPLY_STATUS_NOT_CHARGING=3\n"
        "uint8 POWER_SUPPLY_STATUS_FULL=4\n"
        "uint8 POWER_SUPPLY_HEALTH_UNKNOWN=0\n"
        "uint8 POWER_SUPPLY_HEALTH_GOOD=1\n"
        "uint8 POWER_SUPPLY_HEALTH_OVERHEAT=2\n"
        "uint8 POWER_SUPPLY_HEALTH_DEAD=3\n"
        "uint8 POWER_SUPPLY_HEALTH_OVERVOLTAGE=4\n"
        "uint8 POWER_SUPPLY_HEALTH_UNSPEC_FAILURE=5\n"
        "uint8 POWER_SUPPLY_HEALTH_COLD=6\n"
        "uint8 POWER_SUPPLY_HEALTH_WATCHDOG_TIMER_EXPIRE=7\n"
        "uint8 POWER_SUPPLY_HEALTH_SAFETY_TIMER_EXPIRE=8\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_UNKNOWN=0\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_NIMH=1\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_LION=2\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_LIPO=3\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_LIFE=4\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_NICD=5\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_LIMN=6\n"
        "std_msgs/Header header\n"
        "float32 voltage\n"
        "float32 temperature\n"
        "float32 current\n"
        "float32 charge\n"
        "float32 capacity\n"
        "float32 design_capacity\n"
        "float32 percentage\n"
        "uint8 power_supply_status\n"
        "uint8 power_supply_health\n"
        "uint8 power_supply_technology\n"
        "bool present\n"
        "float32[] cell_voltage\n"
        "float32[] cell_temperature\n"
        "string location\n"
        "string serial_number"
    ),
    "sensor_msgs/CameraInfo": (
        "std_msgs/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "string distortion_model\n"
        "float64[] D\n"
        "float64[9] K\n"
        "float64[9] R\n"
        "float64[12] P\n"
        "uint32 binning_x\n"
        "uint32 binning_y\n"
        "sensor_msgs/RegionOfInterest roi"
    ),
    "sensor_msgs/ChannelFloat32": "string name\nfloat32[] values",
    "sensor_msgs/CompressedImage": "std_msgs/Header header\nstring format\nuint8[] data",
    "sensor_msgs/FluidPressure": "std_msgs/Header header\nfloat64 fluid_pressure\nfloat64 variance",
    "sensor_msgs/Illuminance": "std_msgs/Header header\nfloat64 illuminance\nfloat64 variance",
    "sensor_msgs/Image": (
        "std_msgs/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "string encoding\n"
        "uint8 is_bigendian\n"
        "uint32 step\n"
        "uint8[] data"
    ),
    "sensor_msgs/Imu": (
        "std_msgs/Header header\n"
        "geometry_msgs/Quaternion orientation\n"
        "float64[9] orientation_covariance\n"
        "geometry_msgs/Vector3 angular_velocity\n"
        "float64[9] angular_velocity_covariance\n"
        "geometry_msgs/Vector3 linear_acceleration\n"
        "float64[9] linear_acceleration_covariance"
    ),
    "sensor_msgs/JointState": (
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort"
    ),
    "sensor_msgs/Joy": "std_msgs/Header header\nfloat32[] axes\nint32[] buttons",
    "sensor_msgs/JoyFeedback": (
        "uint8 TYPE_LED=0\nuint8 TYPE_RUMBLE=1\nuint8 TYPE_BUZZER=2\nuint8 type\nuint8 id\nfloat32 intensity"
    ),
    "sensor_msgs/JoyFeedbackArray": "sensor_msgs/JoyFeedback[] array",
    "sensor_msgs/LaserEcho": "float32[] echoes",
    "sensor_msgs/LaserScan": (
        "std_msgs/Header header\n"
        "float32 angle_min\n"
        "float32 angle_max\n"
        "float32 angle_increment\n"
        "float32 time_increment\n"
        "float32 scan_time\n"
        "float32 range_min\n"
        "float32 range_max\n"
        "float32[] ranges\n"
        "float32[] intensities"
    ),
    "sensor_msgs/MagneticField": (
        "std_msgs/Header header\ngeometry_msgs/Vector3 magnetic_field\nfloat64[9] magnetic_field_covariance"
    ),
    "sensor_msgs/MultiDOFJointState": (
        "std_msgs/Header header\n"
        "string[] joint_names\n"
        "geometry_msgs/Transform[] transforms\n"
        "geometry_msgs/Twist[] twist\n"
        "geometry_msgs/Wrench[] wrench"
    ),
    "sensor_msgs/MultiEchoLaserScan": (
        "std_msgs/Header header\n"
        "float32 angle_min\n"
        "float32 angle_max\n"
        "float32 angle_increment\n"
        "float32 time_increment\n"
        "float32 scan_time\n"
        "float32 range_min\n"
        "float32 range_max\n"
        "sensor_msgs/LaserEcho[] ranges\n"
        "sensor_msgs/LaserEcho[] intensities"
    ),
    "sensor_msgs/NavSatFix": (
        "uint8 COVARIANCE_TYPE_UNKNOWN=0\n"
        "uint8 COVARIANCE_TYPE_APPROXIMATED=1\n"
        "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2\n"
        "uint8 COVARIANCE_TYPE_KNOWN=3\n"
        "std_msgs/Header header\n"
        "sensor_msgs/NavSatStatus status\n"
        "float64 latitude\n"
        "float64 longitude\n"
        "float64 altitude\n"
        "float64[9] position_covariance\n"
        "uint8 position_covariance_type"
    ),
    "sensor_msgs/NavSatStatus": (
        "int8 STATUS_NO_FIX=-1\n"
        "int8 STATUS_FIX=0\n"
        "int8 STATUS_SBAS_FIX=1\n"
        "int8 STATUS_GBAS_FIX=2\n"
        "uint16 SERVICE_GPS=1\n"
        "uint16 SERVICE_GLONASS=2\n"
        "uint16 SERVICE_COMPASS=4\n"
        "uint16 SERVICE_GALILEO=8\n"
        "int8 status\n"
        "uint16 service"
    ),
    "sensor_msgs/PointCloud": (
        "std_msgs/Header header\ngeometry_msgs/Point32[] points\nsensor_msgs/ChannelFloat32[] channels"
    ),
    "sensor_msgs/PointCloud2": (
        "std_msgs/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "sensor_msgs/PointField[] fields\n"
        "bool is_bigendian\n"
        "uint32 point_step\n"
        "uint32 row_step\n"
        "uint8[] data\n"
        "bool is_dense"
    ),
    "sensor_msgs/PointField": (
        "uint8 INT8=1\n"
        "uint8 UINT8=2\n"
        "uint8 INT16=3\n"
        "uint8 UINT16=4\n"
        "uint8 INT32=5\n"
        "uint8 UINT32=6\n"
        "uint8 FLOAT32=7\n"
        "uint8 FLOAT64=8\n"
        "string name\n"
        "uint32 offset\n"
        "uint8 datatype\n"
        "uint32 count"
    ),
    "sensor_msgs/Range": (
        "uint8 ULTRASOUND=0\n"
        "uint8 INFRARED=1\n"
        "std_msgs/Header header\n"
        "uint8 radiation_type\n"
        "float32 field_of_view\n"
        "float32 min_range\n"
        "float32 max_range\n"
        "float32 range"
    ),
    "sensor_msgs/RegionOfInterest": "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify",
    "sensor_msgs/RelativeHumidity": "std_msgs/Header header\nfloat64 relative_humidity\nfloat64 variance",
    "sensor_msgs/Temperature": "std_msgs/Header header\nfloat64 temperature\nfloat64 variance",
    "sensor_msgs/TimeReference": "std_msgs/Header header\ntime time_ref\nstring source",
    "std_msgs/Bool": "bool data",
    "std_msgs/Byte": "byte data",
    "std_msgs/ByteMultiArray": "std_msgs/MultiArrayLayout layout\nbyte[] data",
    "std_msgs/Char": "char data",
    "std_msgs/ColorRGBA": "float32 r\nfloat32 g\nfloat32 b\nfloat32 a",
    "std_msgs/Duration": "duration data",
    "std_msgs/Empty": "",
    "std_msgs/Float32": "float32 data",
    "std_msgs/Float32MultiArray": "std_msgs/MultiArrayLayout layout\nfloat32[] data",
    "std_msgs/Float64": "float64 data",
    "std_msgs/Float64MultiArray": "std_msgs/MultiArrayLayout layout\nfloat64[] data",
    "std_msgs/Header": "uint32 seq\ntime stamp\nstring frame_id",
    "std_msgs/Int16": "int16 data",
    "std_msgs/Int16MultiArray": "std_msgs/MultiArrayLayout layout\nint16[] data",
    "std_msgs/Int32": "int32 data",
    "std_msgs/Int32MultiArray": "std_msgs/MultiArrayLayout layout\nint32[] data",
    "std_msgs/Int64": "int64 data",
    "std_msgs/Int64MultiArray": "std_msgs/MultiArrayLayout layout\nint64[] data",
    "std_msgs/Int8": "int8 data",
    "std_msgs/Int8MultiArray": "std_msgs/MultiArrayLayout layout\nint8[] data",
    "std_msgs/MultiArrayDimension": "string label\nuint32 size\nuint32 stride",
    "std_msgs/MultiArrayLayout": "std_msgs/MultiArrayDimension[] dim\nuint32 data_offset",
    "std_msgs/String": "string data",
    "std_msgs/Time": "time data",
    "std_msgs/UInt16": "uint16 data",
    "std_msgs/UInt16MultiArray": "std_msgs/MultiArrayLayout layout\nuint16[] data",
    "std_msgs/UInt32": "uint32 data",
    "std_msgs/UInt32MultiArray": "std_msgs/MultiArrayLayout layout\nuint32[] data",
    "std_msgs/UInt64": "uint64 data",
    "std_msgs/UInt64MultiArray": "std_msgs/MultiArrayLayout layout\nuint64[] data",
    "std_msgs/UInt8": "uint8 data",
    "std_msgs/UInt8MultiArray": "std_msgs/MultiArrayLayout layout\nuint8[] data",
    "visualization_msgs/ImageMarker": (
        "uint8 CIRCLE=0\n"
        "uint8 LINE_STRIP=1\n"
        "uint8 LINE_LIST=2\n"
        "uint8 POLYGON=3\n"
        "uint8 POINTS=4\n"
        "uint8 ADD=0\n"
        "uint8 REMOVE=1\n"
        "std_msgs/Header header\n"
        "string ns\n"
        "int32 id\n"
        "int32 type\n"
        "int32 action\n"
        "geometry_msgs/Point position\n"
        "float32 scale\n"
        "std_msgs/ColorRGBA outline_color\n"
        "uint8 filled\n"
        "std_msgs/ColorRGBA fill_color\n"
        "duration lifetime\n"
        "geometry_msgs/Point[] points\n"
        "std_msgs/ColorRGBA[] outline_colors"
    ),
    "visualization_msgs/InteractiveMarker": (
        "std_msgs/Header header\n"
        "geometry_msgs/Pose pose\n"
        "string name\n"
        "string description\n"
        "float32 scale\n"
        "visualization_msgs/MenuEntry[] menu_entries\n"
        "visualization_msgs/InteractiveMarkerControl[] controls"
    ),
    "visualization_msgs/InteractiveMarkerControl": (
        "uint8 INHERIT=0\n"
        "uint8 FIXED=1\n"
        "uint8 VIEW_FACING=2\n"
        "uint8 NONE=0\n"
        "uint8 MENU=1\n"
        "uint8 BUTTON=2\n"
        "uint8 MOVE_AXIS=3\n"
        "uint8 MOVE_PLANE=4\n"
        "uint8 ROTATE_AXIS=5\n"
        "uint8 MOVE_ROTATE=6\n"
        "uint8 MOVE_3D=7\n"
        "uint8 ROTATE_3D=8\n"
        "uint8 MOVE_ROTATE_3D=9\n"
        "string name\n"
        "geometry_msgs/Quaternion orientation\n"
        "uint8 orientation_mode\n"
        "uint8 interaction_mode\n"
        "bool always_visible\n"
        "visualization_msgs/Marker[] markers\n"
        "bool independent_marker_orientation\n"
        "string description"
    ),
    "visualization_msgs/InteractiveMarkerFeedback": (
        "uint8 KEEP_ALIVE=0\n"
        "uint8 POSE_UPDATE=1\n"
        "uint8 MENU_SELECT=2\n"
        "uint8 BUTTON_CLICK=3\n"
        "uint8 MOUSE_DOWN=4\n"
        "uint8 MOUSE_UP=5\n"
        "std_msgs/Header header\n"
        "string client_id\n"
        "string marker_name\n"
        "string control_name\n"
        "uint8 event_type\n"
        "geometry_msgs/Pose pose\n"
        "uint32 menu_entry_id\n"
        "geometry_msgs/Point mouse_point\n"
        "bool mouse_point_valid"
    ),
    "visualization_msgs/InteractiveMarkerInit": (
        "string server_id\nuint64 seq_num\nvisualization_msgs/InteractiveMarker[] markers"
    ),
    "visualization_msgs/InteractiveMarkerPose": "std_msgs/Header header\ngeometry_msgs/Pose pose\nstring name",
    "visualization_msgs/InteractiveMarkerUpdate": (
        "uint8 KEEP_ALIVE=0\n"
        "uint8 UPDATE=1\n"
        "string server_id\n"
        "uint64 seq_num\n"
        "uint8 type\n"
        "visualization_msgs/InteractiveMarker[] markers\n"
        "visualization_msgs/InteractiveMarkerPose[] poses\n"
        "string[] erases"
    ),
    "visualization_msgs/Marker": (
        "uint8 ARROW=0\n"
        "uint8 CUBE=1\n"
        "uint8 SPHERE=2\n"
        "uint8 CYLINDER=3\n"
        "uint8 LINE_STRIP=4\n"
        "uint8 LINE_LIST=5\n"
        "uint8 CUBE_LIST=6\n"
        "uint8 SPHERE_LIST=7\n"
        "uint8 POINTS=8\n"
        "uint8 TEXT_VIEW_FACING=9\n"
        "uint8 MESH_RESOURCE=10\n"
        "uint8 TRIANGLE_LIST=11\n"
        "uint8 ADD=0\n"
        "uint8 MODIFY=0\n"
        "uint8 DELETE=2\n"
        "uint8 DELETEALL=3\n"
        "std_msgs/Header header\n"
        "string ns\n"
        "int32 id\n"
        "int32 type\n"
        "int32 action\n"
        "geometry_msgs/Pose pose\n"
        "geometry_msgs/Vector3 scale\n"
        "std_msgs/ColorRGBA color\n"
        "duration lifetime\n"
        "bool frame_locked\n"
        "geometry_msgs/Point[] points\n"
        "std_msgs/ColorRGBA[] colors\n"
        "string text\n"
        "string mesh_resource\n"
        "bool mesh_use_embedded_materials"
    ),
    "visualization_msgs/MarkerArray": "visualization_msgs/Marker[] markers",
    "visualization_msgs/MenuEntry": (
        "uint8 FEEDBACK=0\n"
        "uint8 ROSRUN=1\n"
        "uint8 ROSLAUNCH=2\n"
        "uint32 id\n"
        "uint32 parent_id\n"
        "string title\n"
        "string command\n"
        "uint8 command_type"
    ),
}
"""The message types by their names, ``std_msgs/Header``."""
