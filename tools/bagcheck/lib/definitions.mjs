// The ROS 2 message definitions (ros2msg text, as MCAP "ros2msg" schemas and rosbag2's
// message_definitions table carry them) of every type the checks write or read, written down from
// the interface field lists, and the CDR writers/readers that @foxglove/rosmsg2-serialization
// builds from them once parsed by @foxglove/rosmsg.
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";

const SEPARATOR = "=".repeat(80);

// Field lists of each type, by ROS 1-style name (the spelling of the "MSG:" lines).
const FIELDS = {
  "builtin_interfaces/Time": ["int32 sec", "uint32 nanosec"],
  "std_msgs/Header": ["builtin_interfaces/Time stamp", "string frame_id"],
  "std_msgs/String": ["string data"],
  "geometry_msgs/Vector3": ["float64 x", "float64 y", "float64 z"],
  "geometry_msgs/Point": ["float64 x", "float64 y", "float64 z"],
  "geometry_msgs/Quaternion": ["float64 x 0", "float64 y 0", "float64 z 0", "float64 w 1"],
  "geometry_msgs/Pose": ["geometry_msgs/Point position", "geometry_msgs/Quaternion orientation"],
  "geometry_msgs/PoseWithCovariance": ["geometry_msgs/Pose pose", "float64[36] covariance"],
  "geometry_msgs/Twist": ["geometry_msgs/Vector3 linear", "geometry_msgs/Vector3 angular"],
  "geometry_msgs/TwistWithCovariance": ["geometry_msgs/Twist twist", "float64[36] covariance"],
  "geometry_msgs/Transform": [
    "geometry_msgs/Vector3 translation",
    "geometry_msgs/Quaternion rotation",
  ],
  "geometry_msgs/TransformStamped": [
    "std_msgs/Header header",
    "string child_frame_id",
    "geometry_msgs/Transform transform",
  ],
  "tf2_msgs/TFMessage": ["geometry_msgs/TransformStamped[] transforms"],
  "nav_msgs/Odometry": [
    "std_msgs/Header header",
    "string child_frame_id",
    "geometry_msgs/PoseWithCovariance pose",
    "geometry_msgs/TwistWithCovariance twist",
  ],
  "sensor_msgs/LaserScan": [
    "std_msgs/Header header",
    "float32 angle_min",
    "float32 angle_max",
    "float32 angle_increment",
    "float32 time_increment",
    "float32 scan_time",
    "float32 range_min",
    "float32 range_max",
    "float32[] ranges",
    "float32[] intensities",
  ],
  "sensor_msgs/Image": [
    "std_msgs/Header header",
    "uint32 height",
    "uint32 width",
    "string encoding",
    "uint8 is_bigendian",
    "uint32 step",
    "uint8[] data",
  ],
  "sensor_msgs/CompressedImage": ["std_msgs/Header header", "string format", "uint8[] data"],
  "sensor_msgs/RegionOfInterest": [
    "uint32 x_offset",
    "uint32 y_offset",
    "uint32 height",
    "uint32 width",
    "bool do_rectify",
  ],
  "sensor_msgs/CameraInfo": [
    "std_msgs/Header header",
    "uint32 height",
    "uint32 width",
    "string distortion_model",
    "float64[] d",
    "float64[9] k",
    "float64[9] r",
    "float64[12] p",
    "uint32 binning_x",
    "uint32 binning_y",
    "sensor_msgs/RegionOfInterest roi",
  ],
};

// "sensor_msgs/msg/LaserScan" -> "sensor_msgs/LaserScan".
export function shortName(type) {
  return type.replace("/msg/", "/");
}

// Complex field types of one type, depth first, each once.
function dependencies(name, seen = new Set()) {
  for (const line of FIELDS[name]) {
    const fieldType = line.split(" ")[0].replace(/\[\d*\]$/, "");
    if (fieldType.includes("/") && !seen.has(fieldType)) {
      seen.add(fieldType);
      dependencies(fieldType, seen);
    }
  }
  return seen;
}

export function isKnownType(type) {
  return Object.hasOwn(FIELDS, shortName(type)) && shortName(type).split("/")[0] !== "builtin_interfaces";
}

// The ros2msg text of `type` with its dependencies after "=====" separators.
export function definitionText(type) {
  const name = shortName(type);
  if (!Object.hasOwn(FIELDS, name)) throw new Error(`no definition for ${type}`);
  const parts = [FIELDS[name].join("\n")];
  for (const dep of dependencies(name)) {
    parts.push(`${SEPARATOR}\nMSG: ${dep}\n${FIELDS[dep].join("\n")}`);
  }
  return parts.join("\n") + "\n";
}

const writers = new Map();
const readers = new Map();

export function writerFor(type) {
  if (!writers.has(type)) writers.set(type, new MessageWriter(parse(definitionText(type), { ros2: true })));
  return writers.get(type);
}

// A reader from the given schema text (the bag's own) or, without one, from ours.
export function readerFor(type, schemaText) {
  const text = schemaText ?? definitionText(type);
  const key = `${type}\n${text}`;
  if (!readers.has(key)) readers.set(key, new MessageReader(parse(text, { ros2: true })));
  return readers.get(key);
}
