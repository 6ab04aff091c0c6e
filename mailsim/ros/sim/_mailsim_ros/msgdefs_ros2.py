"""Every message type of the simulated ROS 2 (Jazzy), as its .msg text.

Written by ``python -m mailsim.ros.msggen`` from rosbags' ros2_jazzy typestore: do not edit.

A type's text is a line per constant, ``TYPE NAME=VALUE``, then a line per field, ``TYPE NAME``, the types
with their full names and bounds (``builtin_interfaces/msg/Time``, ``rcl_interfaces/msg/IntegerRange[<=1]``,
``float64[36]``, ``uint8[]``); a field with a default value in its .msg has it after its name, as a Python
literal. ``_mailsim_ros.idl`` makes the classes.
"""

DEFINITIONS = {
    "builtin_interfaces/msg/Duration": "int32 sec\nuint32 nanosec",
    "builtin_interfaces/msg/Time": "int32 sec\nuint32 nanosec",
    "geometry_msgs/msg/Accel": "geometry_msgs/msg/Vector3 linear\ngeometry_msgs/msg/Vector3 angular",
    "geometry_msgs/msg/AccelStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Accel accel",
    "geometry_msgs/msg/AccelWithCovariance": "geometry_msgs/msg/Accel accel\nfloat64[36] covariance",
    "geometry_msgs/msg/AccelWithCovarianceStamped": (
        "std_msgs/msg/Header header\ngeometry_msgs/msg/AccelWithCovariance accel"
    ),
    "geometry_msgs/msg/Inertia": (
        "float64 m\n"
        "geometry_msgs/msg/Vector3 com\n"
        "float64 ixx\n"
        "float64 ixy\n"
        "float64 ixz\n"
        "float64 iyy\n"
        "float64 iyz\n"
        "float64 izz"
    ),
    "geometry_msgs/msg/InertiaStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Inertia inertia",
    "geometry_msgs/msg/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/msg/Point32": "float32 x\nfloat32 y\nfloat32 z",
    "geometry_msgs/msg/PointStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Point point",
    "geometry_msgs/msg/Polygon": "geometry_msgs/msg/Point32[] points",
    "geometry_msgs/msg/PolygonInstance": "geometry_msgs/msg/Polygon polygon\nint64 id",
    "geometry_msgs/msg/PolygonInstanceStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/PolygonInstance polygon",
    "geometry_msgs/msg/PolygonStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Polygon polygon",
    "geometry_msgs/msg/Pose": "geometry_msgs/msg/Point position\ngeometry_msgs/msg/Quaternion orientation",
    "geometry_msgs/msg/Pose2D": "float64 x\nfloat64 y\nfloat64 theta",
    "geometry_msgs/msg/PoseArray": "std_msgs/msg/Header header\ngeometry_msgs/msg/Pose[] poses",
    "geometry_msgs/msg/PoseStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Pose pose",
    "geometry_msgs/msg/PoseWithCovariance": "geometry_msgs/msg/Pose pose\nfloat64[36] covariance",
    "geometry_msgs/msg/PoseWithCovarianceStamped": (
        "std_msgs/msg/Header header\ngeometry_msgs/msg/PoseWithCovariance pose"
    ),
    "geometry_msgs/msg/Quaternion": "float64 x 0.0\nfloat64 y 0.0\nfloat64 z 0.0\nfloat64 w 1.0",
    "geometry_msgs/msg/QuaternionStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Quaternion quaternion",
    "geometry_msgs/msg/Transform": "geometry_msgs/msg/Vector3 translation\ngeometry_msgs/msg/Quaternion rotation",
    "geometry_msgs/msg/TransformStamped": (
        "std_msgs/msg/Header header\nstring child_frame_id\ngeometry_msgs/msg/Transform transform"
    ),
    "geometry_msgs/msg/Twist": "geometry_msgs/msg/Vector3 linear\ngeometry_msgs/msg/Vector3 angular",
    "geometry_msgs/msg/TwistStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Twist twist",
    "geometry_msgs/msg/TwistWithCovariance": "geometry_msgs/msg/Twist twist\nfloat64[36] covariance",
    "geometry_msgs/msg/TwistWithCovarianceStamped": (
        "std_msgs/msg/Header header\ngeometry_msgs/msg/TwistWithCovariance twist"
    ),
    "geometry_msgs/msg/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/msg/Vector3Stamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Vector3 vector",
    "geometry_msgs/msg/VelocityStamped": (
        "std_msgs/msg/Header header\nstring body_frame_id\nstring reference_frame_id\ngeometry_msgs/msg/Twist velocity"
    ),
    "geometry_msgs/msg/Wrench": "geometry_msgs/msg/Vector3 force\ngeometry_msgs/msg/Vector3 torque",
    "geometry_msgs/msg/WrenchStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Wrench wrench",
    "nav_msgs/msg/GridCells": (
        "std_msgs/msg/Header header\nfloat32 cell_width\nfloat32 cell_height\ngeometry_msgs/msg/Point[] cells"
    ),
    "nav_msgs/msg/MapMetaData": (
        "builtin_interfaces/msg/Time map_load_time\n"
        "float32 resolution\n"
        "uint32 width\n"
        "uint32 height\n"
        "geometry_msgs/msg/Pose origin"
    ),
    "nav_msgs/msg/OccupancyGrid": "std_msgs/msg/Header header\nnav_msgs/msg/MapMetaData info\nint8[] data",
    "nav_msgs/msg/Odometry": (
        "std_msgs/msg/Header header\n"
        "string child_frame_id\n"
        "geometry_msgs/msg/PoseWithCovariance pose\n"
        "geometry_msgs/msg/TwistWithCovariance twist"
    ),
    "nav_msgs/msg/Path": "std_msgs/msg/Header header\ngeometry_msgs/msg/PoseStamped[] poses",
    "rcl_interfaces/msg/FloatingPointRange": "float64 from_value\nfloat64 to_value\nfloat64 step",
    "rcl_interfaces/msg/IntegerRange": "int64 from_value\nint64 to_value\nuint64 step",
    "rcl_interfaces/msg/ListParametersResult": "string[] names\nstring[] prefixes",
    "rcl_interfaces/msg/Log": (
        "uint8 DEBUG=10\n"
        "uint8 INFO=20\n"
        "uint8 WARN=30\n"
        "uint8 ERROR=40\n"
        "uint8 FATAL=50\n"
        "builtin_interfaces/msg/Time stamp\n"
        "uint8 level\n"
        "string name\n"
        "string msg\n"
        "string file\n"
        "string function\n"
        "uint32 line"
    ),
    "rcl_interfaces/msg/LoggerLevel": (
        "uint8 LOG_LEVEL_UNKNOWN=0\n"
        "uint8 LOG_LEVEL_DEBUG=10\n"
        "uint8 LOG_LEVEL_INFO=20\n"
        "uint8 LOG_LEVEL_WARN=30\n"
        "uint8 LOG_LEVEL_ERROR=40\n"
        "uint8 LOG_LEVEL_FATAL=50\n"
        "string name\n"
        "uint32 level"
    ),
    "rcl_interfaces/msg/Parameter": "string name\nrcl_interfaces/msg/ParameterValue value",
    "rcl_interfaces/msg/ParameterDescriptor": (
        "string name\n"
        "uint8 type\n"
        "string description\n"
        "string additional_constraints\n"
        "bool read_only False\n"
        "bool dynamic_typing False\n"
        "rcl_interfaces/msg/FloatingPointRange[<=1] floating_point_range\n"
        "rcl_interfaces/msg/IntegerRange[<=1] integer_range"
    ),
    "rcl_interfaces/msg/ParameterEvent": (
        "builtin_interfaces/msg/Time stamp\n"
        "string node\n"
        "rcl_interfaces/msg/Parameter[] new_parameters\n"
        "rcl_interfaces/msg/Parameter[] changed_parameters\n"
        "rcl_interfaces/msg/Parameter[] deleted_parameters"
    ),
    "rcl_interfaces/msg/ParameterEventDescriptors": (
        "rcl_interfaces/msg/ParameterDescriptor[] new_parameters\n"
        "rcl_interfaces/msg/ParameterDescriptor[] changed_parameters\n"
        "rcl_interfaces/msg/ParameterDescriptor[] deleted_parameters"
    ),
    "rcl_interfaces/msg/ParameterType": (
        "uint8 PARAMETER_NOT_SET=0\n"
        "uint8 PARAMETER_BOOL=1\n"
        "uint8 PARAMETER_INTEGER=2\n"
        "uint8 PARAMETER_DOUBLE=3\n"
        "uint8 PARAMETER_STRING=4\n"
        "uint8 PARAMETER_BYTE_ARRAY=5\n"
        "uint8 PARAMETER_BOOL_ARRAY=6\n"
        "uint8 PARAMETER_INTEGER_ARRAY=7\n"
        "uint8 PARAMETER_DOUBLE_ARRAY=8\n"
        "uint8 PARAMETER_STRING_ARRAY=9"
    ),
    "rcl_interfaces/msg/ParameterValue": (
        "uint8 type\n"
        "bool bool_value\n"
        "int64 integer_value\n"
        "float64 double_value\n"
        "string string_value\n"
        "byte[] byte_array_value\n"
        "bool[] bool_array_value\n"
        "int64[] integer_array_value\n"
        "float64[] double_array_value\n"
        "string[] string_array_value"
    ),
    "rcl_interfaces/msg/SetLoggerLevelsResult": "bool successful\nstring reason",
    "rcl_interfaces/msg/SetParametersResult": "bool successful\nstring reason",
    "rosgraph_msgs/msg/Clock": "builtin_interfaces/msg/Time clock",
    "sensor_msgs/msg/BatteryState": (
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
        "uint8 POWER_SUPPLY_TECHNOLOGY_TERNARY=7\n"
        "uint8 POWER_SUPPLY_TECHNOLOGY_VRLA=8\n"
        "std_msgs/msg/Header header\n"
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
    "sensor_msgs/msg/CameraInfo": (
        "std_msgs/msg/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "string distortion_model\n"
        "float64[] d\n"
        "float64[9] k\n"
        "float64[9] r\n"
        "float64[12] p\n"
        "uint32 binning_x\n"
        "uint32 binning_y\n"
        "sensor_msgs/msg/RegionOfInterest roi"
    ),
    "sensor_msgs/msg/ChannelFloat32": "string name\nfloat32[] values",
    "sensor_msgs/msg/CompressedImage": "std_msgs/msg/Header header\nstring format\nuint8[] data",
    "sensor_msgs/msg/FluidPressure": "std_msgs/msg/Header header\nfloat64 fluid_pressure\nfloat64 variance",
    "sensor_msgs/msg/Illuminance": "std_msgs/msg/Header header\nfloat64 illuminance\nfloat64 variance",
    "sensor_msgs/msg/Image": (
        "std_msgs/msg/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "string encoding\n"
        "uint8 is_bigendian\n"
        "uint32 step\n"
        "uint8[] data"
    ),
    "sensor_msgs/msg/Imu": (
        "std_msgs/msg/Header header\n"
        "geometry_msgs/msg/Quaternion orientation\n"
        "float64[9] orientation_covariance\n"
        "geometry_msgs/msg/Vector3 angular_velocity\n"
        "float64[9] angular_velocity_covariance\n"
        "geometry_msgs/msg/Vector3 linear_acceleration\n"
        "float64[9] linear_acceleration_covariance"
    ),
    "sensor_msgs/msg/JointState": (
        "std_msgs/msg/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort"
    ),
    "sensor_msgs/msg/Joy": "std_msgs/msg/Header header\nfloat32[] axes\nint32[] buttons",
    "sensor_msgs/msg/JoyFeedback": (
        "uint8 TYPE_LED=0\nuint8 TYPE_RUMBLE=1\nuint8 TYPE_BUZZER=2\nuint8 type\nuint8 id\nfloat32 intensity"
    ),
    "sensor_msgs/msg/JoyFeedbackArray": "sensor_msgs/msg/JoyFeedback[] array",
    "sensor_msgs/msg/LaserEcho": "float32[] echoes",
    "sensor_msgs/msg/LaserScan": (
        "std_msgs/msg/Header header\n"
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
    "sensor_msgs/msg/MagneticField": (
        "std_msgs/msg/Header header\ngeometry_msgs/msg/Vector3 magnetic_field\nfloat64[9] magnetic_field_covariance"
    ),
    "sensor_msgs/msg/MultiDOFJointState": (
        "std_msgs/msg/Header header\n"
        "string[] joint_names\n"
        "geometry_msgs/msg/Transform[] transforms\n"
        "geometry_msgs/msg/Twist[] twist\n"
        "geometry_msgs/msg/Wrench[] wrench"
    ),
    "sensor_msgs/msg/MultiEchoLaserScan": (
        "std_msgs/msg/Header header\n"
        "float32 angle_min\n"
        "float32 angle_max\n"
        "float32 angle_increment\n"
        "float32 time_increment\n"
        "float32 scan_time\n"
        "float32 range_min\n"
        "float32 range_max\n"
        "sensor_msgs/msg/LaserEcho[] ranges\n"
        "sensor_msgs/msg/LaserEcho[] intensities"
    ),
    "sensor_msgs/msg/NavSatFix": (
        "uint8 COVARIANCE_TYPE_UNKNOWN=0\n"
        "uint8 COVARIANCE_TYPE_APPROXIMATED=1\n"
        "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2\n"
        "uint8 COVARIANCE_TYPE_KNOWN=3\n"
        "std_msgs/msg/Header header\n"
        "sensor_msgs/msg/NavSatStatus status\n"
        "float64 latitude\n"
        "float64 longitude\n"
        "float64 altitude\n"
        "float64[9] position_covariance\n"
        "uint8 position_covariance_type"
    ),
    "sensor_msgs/msg/NavSatStatus": (
        "int8 STATUS_UNKNOWN=-2\n"
        "int8 STATUS_NO_FIX=-1\n"
        "int8 STATUS_FIX=0\n"
        "int8 STATUS_SBAS_FIX=1\n"
        "int8 STATUS_GBAS_FIX=2\n"
        "uint16 SERVICE_UNKNOWN=0\n"
        "uint16 SERVICE_GPS=1\n"
        "uint16 SERVICE_GLONASS=2\n"
        "uint16 SERVICE_COMPASS=4\n"
        "uint16 SERVICE_GALILEO=8\n"
        "int8 status -2\n"
        "uint16 service"
    ),
    "sensor_msgs/msg/PointCloud": (
        "std_msgs/msg/Header header\ngeometry_msgs/msg/Point32[] points\nsensor_msgs/msg/ChannelFloat32[] channels"
    ),
    "sensor_msgs/msg/PointCloud2": (
        "std_msgs/msg/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "sensor_msgs/msg/PointField[] fields\n"
        "bool is_bigendian\n"
        "uint32 point_step\n"
        "uint32 row_step\n"
        "uint8[] data\n"
        "bool is_dense"
    ),
    "sensor_msgs/msg/PointField": (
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
    "sensor_msgs/msg/Range": (
        "uint8 ULTRASOUND=0\n"
        "uint8 INFRARED=1\n"
        "std_msgs/msg/Header header\n"
        "uint8 radiation_type\n"
        "float32 field_of_view\n"
        "float32 min_range\n"
        "float32 max_range\n"
        "float32 range\n"
        "float32 variance"
    ),
    "sensor_msgs/msg/RegionOfInterest": (
        "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify"
    ),
    "sensor_msgs/msg/RelativeHumidity": "std_msgs/msg/Header header\nfloat64 relative_humidity\nfloat64 variance",
    "sensor_msgs/msg/Temperature": "std_msgs/msg/Header header\nfloat64 temperature\nfloat64 variance",
    "sensor_msgs/msg/TimeReference": "std_msgs/msg/Header header\nbuiltin_interfaces/msg/Time time_ref\nstring source",
    "std_msgs/msg/Bool": "bool data",
    "std_msgs/msg/Byte": "byte data",
    "std_msgs/msg/ByteMultiArray": "std_msgs/msg/MultiArrayLayout layout\nbyte[] data",
    "std_msgs/msg/Char": "char data",
    "std_msgs/msg/ColorRGBA": "float32 r\nfloat32 g\nfloat32 b\nfloat32 a",
    "std_msgs/msg/Empty": "",
    "std_msgs/msg/Float32": "float32 data",
    "std_msgs/msg/Float32MultiArray": "std_msgs/msg/MultiArrayLayout layout\nfloat32[] data",
    "std_msgs/msg/Float64": "float64 data",
    "std_msgs/msg/Float64MultiArray": "std_msgs/msg/MultiArrayLayout layout\nfloat64[] data",
    "std_msgs/msg/Header": "builtin_interfaces/msg/Time stamp\nstring frame_id",
    "std_msgs/msg/Int16": "int16 data",
    "std_msgs/msg/Int16MultiArray": "std_msgs/msg/MultiArrayLayout layout\nint16[] data",
    "std_msgs/msg/Int32": "int32 data",
    "std_msgs/msg/Int32MultiArray": "std_msgs/msg/MultiArrayLayout layout\nint32[] data",
    "std_msgs/msg/Int64": "int64 data",
    "std_msgs/msg/Int64MultiArray": "std_msgs/msg/MultiArrayLayout layout\nint64[] data",
    "std_msgs/msg/Int8": "int8 data",
    "std_msgs/msg/Int8MultiArray": "std_msgs/msg/MultiArrayLayout layout\nint8[] data",
    "std_msgs/msg/MultiArrayDimension": "string label\nuint32 size\nuint32 stride",
    "std_msgs/msg/MultiArrayLayout": "std_msgs/msg/MultiArrayDimension[] dim\nuint32 data_offset",
    "std_msgs/msg/String": "string data",
    "std_msgs/msg/UInt16": "uint16 data",
    "std_msgs/msg/UInt16MultiArray": "std_msgs/msg/MultiArrayLayout layout\nuint16[] data",
    "std_msgs/msg/UInt32": "uint32 data",
    "std_msgs/msg/UInt32MultiArray": "std_msgs/msg/MultiArrayLayout layout\nuint32[] data",
    "std_msgs/msg/UInt64": "uint64 data",
    "std_msgs/msg/UInt64MultiArray": "std_msgs/msg/MultiArrayLayout layout\nuint64[] data",
    "std_msgs/msg/UInt8": "uint8 data",
    "std_msgs/msg/UInt8MultiArray": "std_msgs/msg/MultiArrayLayout layout\nuint8[] data",
    "tf2_msgs/msg/TF2Error": (
        "uint8 NO_ERROR=0\n"
        "uint8 LOOKUP_ERROR=1\n"
        "uint8 CONNECTIVITY_ERROR=2\n"
        "uint8 EXTRAPOLATION_ERROR=3\n"
        "uint8 INVALID_ARGUMENT_ERROR=4\n"
        "uint8 TIMEOUT_ERROR=5\n"
        "uint8 TRANSFORM_ERROR=6\n"
        "uint8 error\n"
        "string error_string"
    ),
    "tf2_msgs/msg/TFMessage": "geometry_msgs/msg/TransformStamped[] transforms",
    "visualization_msgs/msg/ImageMarker": (
        "int32 CIRCLE=0\n"
        "int32 LINE_STRIP=1\n"
        "int32 LINE_LIST=2\n"
        "int32 POLYGON=3\n"
        "int32 POINTS=4\n"
        "int32 ADD=0\n"
        "int32 REMOVE=1\n"
        "std_msgs/msg/Header header\n"
        "string ns\n"
        "int32 id\n"
        "int32 type\n"
        "int32 action\n"
        "geometry_msgs/msg/Point position\n"
        "float32 scale\n"
        "std_msgs/msg/ColorRGBA outline_color\n"
        "uint8 filled\n"
        "std_msgs/msg/ColorRGBA fill_color\n"
        "builtin_interfaces/msg/Duration lifetime\n"
        "geometry_msgs/msg/Point[] points\n"
        "std_msgs/msg/ColorRGBA[] outline_colors"
    ),
    "visualization_msgs/msg/InteractiveMarker": (
        "std_msgs/msg/Header header\n"
        "geometry_msgs/msg/Pose pose\n"
        "string name\n"
        "string description\n"
        "float32 scale\n"
        "visualization_msgs/msg/MenuEntry[] menu_entries\n"
        "visualization_msgs/msg/InteractiveMarkerControl[] controls"
    ),
    "visualization_msgs/msg/InteractiveMarkerControl": (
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
        "geometry_msgs/msg/Quaternion orientation\n"
        "uint8 orientation_mode\n"
        "uint8 interaction_mode\n"
        "bool always_visible\n"
        "visualization_msgs/msg/Marker[] markers\n"
        "bool independent_marker_orientation\n"
        "string description"
    ),
    "visualization_msgs/msg/InteractiveMarkerFeedback": (
        "uint8 KEEP_ALIVE=0\n"
        "uint8 POSE_UPDATE=1\n"
        "uint8 MENU_SELECT=2\n"
        "uint8 BUTTON_CLICK=3\n"
        "uint8 MOUSE_DOWN=4\n"
        "uint8 MOUSE_UP=5\n"
        "std_msgs/msg/Header header\n"
        "string client_id\n"
        "string marker_name\n"
        "string control_name\n"
        "uint8 event_type\n"
        "geometry_msgs/msg/Pose pose\n"
        "uint32 menu_entry_id\n"
        "geometry_msgs/msg/Point mouse_point\n"
        "bool mouse_point_valid"
    ),
    "visualization_msgs/msg/InteractiveMarkerInit": (
        "string server_id\nuint64 seq_num\nvisualization_msgs/msg/InteractiveMarker[] markers"
    ),
    "visualization_msgs/msg/InteractiveMarkerPose": (
        "std_msgs/msg/Header header\ngeometry_msgs/msg/Pose pose\nstring name"
    ),
    "visualization_msgs/msg/InteractiveMarkerUpdate": (
        "uint8 KEEP_ALIVE=0\n"
        "uint8 UPDATE=1\n"
        "string server_id\n"
        "uint64 seq_num\n"
        "uint8 type\n"
        "visualization_msgs/msg/InteractiveMarker[] markers\n"
        "visualization_msgs/msg/InteractiveMarkerPose[] poses\n"
        "string[] erases"
    ),
    "visualization_msgs/msg/Marker": (
        "int32 ARROW=0\n"
        "int32 CUBE=1\n"
        "int32 SPHERE=2\n"
        "int32 CYLINDER=3\n"
        "int32 LINE_STRIP=4\n"
        "int32 LINE_LIST=5\n"
        "int32 CUBE_LIST=6\n"
        "int32 SPHERE_LIST=7\n"
        "int32 POINTS=8\n"
        "int32 TEXT_VIEW_FACING=9\n"
        "int32 MESH_RESOURCE=10\n"
        "int32 TRIANGLE_LIST=11\n"
        "int32 ARROW_STRIP=12\n"
        "int32 ADD=0\n"
        "int32 MODIFY=0\n"
        "int32 DELETE=2\n"
        "int32 DELETEALL=3\n"
        "std_msgs/msg/Header header\n"
        "string ns\n"
        "int32 id\n"
        "int32 type\n"
        "int32 action\n"
        "geometry_msgs/msg/Pose pose\n"
        "geometry_msgs/msg/Vector3 scale\n"
        "std_msgs/msg/ColorRGBA color\n"
        "builtin_interfaces/msg/Duration lifetime\n"
        "bool frame_locked\n"
        "geometry_msgs/msg/Point[] points\n"
        "std_msgs/msg/ColorRGBA[] colors\n"
        "string texture_resource\n"
        "sensor_msgs/msg/CompressedImage texture\n"
        "visualization_msgs/msg/UVCoordinate[] uv_coordinates\n"
        "string text\n"
        "string mesh_resource\n"
        "visualization_msgs/msg/MeshFile mesh_file\n"
        "bool mesh_use_embedded_materials"
    ),
    "visualization_msgs/msg/MarkerArray": "visualization_msgs/msg/Marker[] markers",
    "visualization_msgs/msg/MenuEntry": (
        "uint8 FEEDBACK=0\n"
        "uint8 ROSRUN=1\n"
        "uint8 ROSLAUNCH=2\n"
        "uint32 id\n"
        "uint32 parent_id\n"
        "string title\n"
        "string command\n"
        "uint8 command_type"
    ),
    "visualization_msgs/msg/MeshFile": "string filename\nuint8[] data",
    "visualization_msgs/msg/UVCoordinate": "float32 u\nfloat32 v",
}
"""The message types by their names, ``std_msgs/msg/Header``."""
