// The ROS 2 messages of a ctxmap recording, in log-time order, under the topic and frame names of
// src/ctxmap/bag/conventions.hpp (the names ctxmap export-bag writes and import prefers).
import fs from "node:fs";
import { quaternionFromRpy, OPTICAL_IN_BODY, rosTime } from "./geometry.mjs";
import { pngToBgr8, pngToMono16 } from "./png.mjs";
import { readBeams, readScan } from "./recording.mjs";

export const T = {
  tf: "tf2_msgs/msg/TFMessage",
  odom: "nav_msgs/msg/Odometry",
  scan: "sensor_msgs/msg/LaserScan",
  image: "sensor_msgs/msg/Image",
  compressed: "sensor_msgs/msg/CompressedImage",
  info: "sensor_msgs/msg/CameraInfo",
  string: "std_msgs/msg/String",
};

// The rosbag2 QoS of latched topics (conventions.hpp kTransientLocalQos).
export const TRANSIENT_LOCAL_QOS =
  "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 1\n  deadline:\n    sec: 2147483647\n" +
  "    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n" +
  "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n" +
  "  avoid_ros_namespace_conventions: false\n";

export const LATCHED = new Set(["/tf_static", "/ground_truth/objects", "/ground_truth/scene"]);

const header = (stamp, frame) => ({ stamp: rosTime(stamp), frame_id: frame });

function transform(stamp, parent, child, xyz, rotation) {
  return {
    header: header(stamp, parent),
    child_frame_id: child,
    transform: { translation: { x: xyz.x, y: xyz.y, z: xyz.z }, rotation },
  };
}

function staticTransforms(cal, stamp) {
  const rpy = (e) => quaternionFromRpy(e.roll, e.pitch, e.yaw);
  const transforms = cal.lasers.map((l) => transform(stamp, "base_link", `${l.name}_laser`, l.base_to_laser, rpy(l.base_to_laser)));
  const cam = cal.camera.base_to_camera;
  transforms.push(transform(stamp, "base_link", "camera_link", cam, rpy(cam)));
  transforms.push(transform(stamp, "camera_link", "camera_optical_frame", { x: 0, y: 0, z: 0 }, OPTICAL_IN_BODY));
  return { transforms };
}

function odometry(stamp, frame, pose) {
  return {
    header: header(stamp, frame),
    child_frame_id: "base_link",
    pose: {
      pose: { position: { x: pose.x, y: pose.y, z: 0 }, orientation: quaternionFromRpy(0, 0, pose.theta) },
      covariance: new Float64Array(36),
    },
    twist: { twist: { linear: { x: 0, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } }, covariance: new Float64Array(36) },
  };
}

function laserScan(rec, laser, stamp, ranges, intensities) {
  return {
    header: header(stamp, `${laser.name}_laser`),
    angle_min: laser.angle_min,
    angle_max: laser.angle_max,
    angle_increment: laser.angle_increment,
    time_increment: 0,
    scan_time: rec.laserHz > 0 ? 1 / rec.laserHz : 0,
    range_min: laser.range_min,
    range_max: laser.range_max,
    ranges,
    intensities,
  };
}

function cameraInfo(cam, stamp) {
  const { fx, fy, cx, cy } = cam;
  return {
    header: header(stamp, "camera_optical_frame"),
    height: cam.height,
    width: cam.width,
    distortion_model: "plumb_bob",
    d: cam.distortion,
    k: [fx, 0, cx, 0, fy, cy, 0, 0, 1],
    r: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    p: [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0],
    binning_x: 0,
    binning_y: 0,
    roi: { x_offset: 0, y_offset: 0, height: 0, width: 0, do_rectify: false },
  };
}

function isPng(bytes) {
  return bytes.length >= 4 && bytes[0] === 0x89 && bytes.toString("latin1", 1, 4) === "PNG";
}

// The camera messages of one frame: CameraInfo, then the image as the file's bytes (compressed)
// or as bgr8 pixels (raw, PNG recordings only: a JPEG decoder here would not match OpenCV's).
function* cameraMessages(rec, frame, images) {
  const stamp = frame.stamp_ns;
  yield { topic: "/camera/camera_info", type: T.info, message: cameraInfo(rec.calibration.camera, stamp) };
  const bytes = fs.readFileSync(frame.image);
  if (images === "jpeg") {
    const format = isPng(bytes) ? "png" : "jpeg";
    yield { topic: "/camera/image_raw/compressed", type: T.compressed, message: { header: header(stamp, "camera_optical_frame"), format, data: new Uint8Array(bytes) } };
    return;
  }
  if (!isPng(bytes)) throw new Error(`${frame.image}: --images raw needs a PNG recording (simulate with image_format: png)`);
  const img = pngToBgr8(bytes, frame.image);
  yield {
    topic: "/camera/image_raw",
    type: T.image,
    message: { header: header(stamp, "camera_optical_frame"), height: img.height, width: img.width, encoding: "bgr8", is_bigendian: 0, step: img.width * 3, data: img.data },
  };
}

function* groundTruthMessages(rec, frame, n) {
  const gt = rec.gt;
  const stamp = frame.stamp_ns;
  if (gt.poses) yield { topic: "/ground_truth/odom", type: T.odom, message: odometry(stamp, "ground_truth", gt.poses[n]) };
  const mask = frame.image ? gt.mask(frame) : "";
  if (mask) {
    const m = pngToMono16(fs.readFileSync(mask), mask);
    yield {
      topic: "/ground_truth/instance_mask",
      type: T.image,
      message: { header: header(stamp, "camera_optical_frame"), height: m.height, width: m.width, encoding: "mono16", is_bigendian: 0, step: m.width * 2, data: m.data },
    };
  }
  for (const [i, laser] of rec.calibration.lasers.entries()) {
    const file = frame.scans[i] ? gt.beams(frame, laser.name) : "";
    if (!file) continue;
    const ids = Float32Array.from(readBeams(file));
    const ranges = readScan(frame.scans[i]);
    yield { topic: `/ground_truth/${laser.name}/beam_ids`, type: T.scan, message: laserScan(rec, laser, stamp, ranges, ids) };
  }
}

function* frameMessages(rec, frame, n, images) {
  const stamp = frame.stamp_ns;
  yield { topic: "/odom", type: T.odom, message: odometry(stamp, "odom", frame.odom) };
  const tf = transform(stamp, "odom", "base_link", { x: frame.odom.x, y: frame.odom.y, z: 0 }, quaternionFromRpy(0, 0, frame.odom.theta));
  yield { topic: "/tf", type: T.tf, message: { transforms: [tf] } };
  for (const [i, laser] of rec.calibration.lasers.entries()) {
    if (!frame.scans[i]) continue;
    yield { topic: `/${laser.name}/scan`, type: T.scan, message: laserScan(rec, laser, stamp, readScan(frame.scans[i]), new Float32Array(0)) };
  }
  if (frame.image) yield* cameraMessages(rec, frame, images);
  if (rec.gt) yield* groundTruthMessages(rec, frame, n);
}

// Every message, each with logTime = its header stamp (the latched ones at the first frame's).
export function* recordingMessages(rec, { images = "jpeg" } = {}) {
  if (rec.frames.length === 0) return;
  const first = rec.frames[0].stamp_ns;
  const at = (m, logTime) => ({ ...m, logTime });
  yield at({ topic: "/tf_static", type: T.tf, message: staticTransforms(rec.calibration, first) }, first);
  if (rec.gt?.objects != null) yield at({ topic: "/ground_truth/objects", type: T.string, message: { data: rec.gt.objects } }, first);
  if (rec.gt?.scene != null) yield at({ topic: "/ground_truth/scene", type: T.string, message: { data: rec.gt.scene } }, first);
  for (const [n, frame] of rec.frames.entries()) {
    for (const m of frameMessages(rec, frame, n, images)) yield at(m, frame.stamp_ns);
  }
}
