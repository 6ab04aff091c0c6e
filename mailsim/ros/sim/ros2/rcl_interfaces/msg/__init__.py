from _mailsim_ros.idl import define

IntegerRange = define(
    "rcl_interfaces/msg/IntegerRange", [("from_value", "int64"), ("to_value", "int64"), ("step", "uint64")]
)
FloatingPointRange = define(
    "rcl_interfaces/msg/FloatingPointRange", [("from_value", "float64"), ("to_value", "float64"), ("step", "float64")]
)
ParameterDescriptor = define(
    "rcl_interfaces/msg/ParameterDescriptor",
    [
        ("name", "string"),
        ("type", "uint8"),
        ("description", "string"),
        ("additional_constraints", "string"),
        ("read_only", "bool"),
        ("dynamic_typing", "bool"),
        ("floating_point_range", "rcl_interfaces/msg/FloatingPointRange[]"),
        ("integer_range", "rcl_interfaces/msg/IntegerRange[]"),
    ],
)
SetParametersResult = define("rcl_interfaces/msg/SetParametersResult", [("successful", "bool"), ("reason", "string")])
ParameterValue = define(
    "rcl_interfaces/msg/ParameterValue",
    [
        ("type", "uint8"),
        ("bool_value", "bool"),
        ("integer_value", "int64"),
        ("double_value", "float64"),
        ("string_value", "string"),
    ],
)
ListParametersResult = define(
    "rcl_interfaces/msg/ListParametersResult", [("names", "string[]"), ("prefixes", "string[]")]
)
