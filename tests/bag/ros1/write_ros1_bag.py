#!/usr/bin/python3
"""Writes a ctxmap recording (docs/recording-format.md) as a ROS 1 bag with Debian's python3-rosbag.

The tests use it as an independent writer: nothing here shares code with ctxmap's reader. Topics and
frames are those of src/ctxmap/bag/conventions.hpp. Run it with Debian's /usr/bin/python3, which
has the rosbag and message modules.

    write_ros1_bag.py REC OUT.bag [--images compressed|raw] [--compression none|bz2|lz4]
"""
import argparse
import csv
import math
import os
import struct
import sys

import genpy
import rosbag
import yaml
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

BASE = "base_link"
ODOM = "odom"
CAMERA = "camera_link"
OPTICAL = "camera_optical_frame"
GT_WORLD = "ground_truth"
CALLERID = "/ctxmap_write_ros1_bag"


def put(bag, topic, msg, t, latched=False):
    """Writes msg with a connection header naming the publisher and, for latched topics, saying so."""
    header = {"callerid": CALLERID, "topic": topic, "type": msg._type, "md5sum": msg._md5sum,
              "message_definition": msg._full_text}
    if latched:
        header["latching"] = "1"
    bag.write(topic, msg, t, connection_header=header)


def stamp(ns):
    return genpy.Time(ns // 1000000000, ns % 1000000000)


def quaternion_rpy(roll, pitch, yaw):
    """(x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def transform(parent, child, ns, xyz, q):
    t = TransformStamped()
    t.header.stamp = stamp(ns)
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = q
    return t


def pose_transform(parent, child, ns, pose):
    return transform(parent, child, ns, (pose["x"], pose["y"], pose["z"]),
                     quaternion_rpy(pose["roll"], pose["pitch"], pose["yaw"]))


def static_transforms(calibration, ns):
    out = [pose_transform(BASE, lz["name"] + "_laser", ns, lz["base_to_laser"])
           for lz in calibration["lasers"]]
    out.append(pose_transform(BASE, CAMERA, ns, calibration["camera"]["base_to_camera"]))
    # The optical frame: z forward (body x), x right (body -y), y down (body -z).
    out.append(transform(CAMERA, OPTICAL, ns, (0.0, 0.0, 0.0), (-0.5, 0.5, -0.5, 0.5)))
    return out


def read_scan(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"CTXSCAN1":
        sys.exit("%s: not a CTXSCAN1 file" % path)
    (n,) = struct.unpack_from("<I", data, 8)
    return list(struct.unpack_from("<%df" % n, data, 12))


def scan_message(laser, ns, ranges, laser_hz):
    m = LaserScan()
    m.header.stamp = stamp(ns)
    m.header.frame_id = laser["name"] + "_laser"
    m.angle_min, m.angle_max = laser["angle_min"], laser["angle_max"]
    m.angle_increment = laser["angle_increment"]
    m.time_increment = 0.0
    m.scan_time = 1.0 / laser_hz if laser_hz > 0 else 0.0
    m.range_min, m.range_max = laser["range_min"], laser["range_max"]
    m.ranges = ranges
    return m


def odometry(parent, ns, x, y, theta):
    m = Odometry()
    m.header.stamp = stamp(ns)
    m.header.frame_id = parent
    m.child_frame_id = BASE
    m.pose.pose.position.x, m.pose.pose.position.y = x, y
    o = m.pose.pose.orientation
    o.x, o.y, o.z, o.w = quaternion_rpy(0.0, 0.0, theta)
    return m


def camera_info(camera, ns):
    m = CameraInfo()
    m.header.stamp = stamp(ns)
    m.header.frame_id = OPTICAL
    m.width, m.height = camera["width"], camera["height"]
    d = camera.get("distortion") or {}
    keys = ["k1", "k2", "p1", "p2", "k3"]
    rational = any(d.get(k, 0) != 0 for k in ("k4", "k5", "k6"))
    if rational:
        keys += ["k4", "k5", "k6"]
    m.distortion_model = "rational_polynomial" if rational else "plumb_bob"
    m.D = [float(d.get(k, 0)) for k in keys]
    fx, fy, cx, cy = camera["fx"], camera["fy"], camera["cx"], camera["cy"]
    m.K = [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
    m.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    m.P = [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return m


def image_message(path, ns, raw):
    with open(path, "rb") as f:
        data = f.read()
    if not raw:
        m = CompressedImage()
        m.format = "png" if data[:8] == b"\x89PNG\r\n\x1a\n" else "jpeg"
        m.data = data
    else:
        import cv2  # only the raw option needs a decoder (python3-opencv)
        import numpy
        pixels = cv2.imdecode(numpy.frombuffer(data, numpy.uint8), cv2.IMREAD_COLOR)
        if pixels is None:
            sys.exit("%s: cannot decode" % path)
        m = Image()
        m.height, m.width = pixels.shape[0], pixels.shape[1]
        m.encoding = "bgr8"
        m.is_bigendian = 0
        m.step = m.width * 3
        m.data = pixels.tobytes()
    m.header.stamp = stamp(ns)
    m.header.frame_id = OPTICAL
    return m


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_ground_truth(bag, rec, first_ns):
    gt = os.path.join(rec, "gt")
    for name, topic in (("objects.yaml", "/ground_truth/objects"), ("scene.yaml", "/ground_truth/scene")):
        if os.path.isfile(os.path.join(gt, name)):
            with open(os.path.join(gt, name)) as f:
                put(bag, topic, String(data=f.read()), stamp(first_ns), latched=True)
    poses = os.path.join(gt, "poses.csv")
    if os.path.isfile(poses):
        for row in read_csv(poses):
            ns = int(row["stamp_ns"])
            m = odometry(GT_WORLD, ns, float(row["x"]), float(row["y"]), float(row["theta"]))
            put(bag, "/ground_truth/odom", m, stamp(ns))


def write_bag(bag, rec, raw_images):
    with open(os.path.join(rec, "recording.yaml")) as f:
        meta = yaml.safe_load(f)
    calibration = meta["calibration"]
    laser_hz = float((meta.get("rates") or {}).get("laser_hz", 0))
    frames = read_csv(os.path.join(rec, "frames.csv"))
    first_ns = int(frames[0]["stamp_ns"]) if frames else 0
    put(bag, "/tf_static", TFMessage(transforms=static_transforms(calibration, first_ns)),
              stamp(first_ns), latched=True)
    write_ground_truth(bag, rec, first_ns)
    image_topic = "/camera/image_raw" if raw_images else "/camera/image_raw/compressed"
    for row in frames:
        ns = int(row["stamp_ns"])
        t = stamp(ns)
        x, y, theta = float(row["odom_x"]), float(row["odom_y"]), float(row["odom_theta"])
        put(bag, "/odom", odometry(ODOM, ns, x, y, theta), t)
        tf = transform(ODOM, BASE, ns, (x, y, 0.0), quaternion_rpy(0.0, 0.0, theta))
        put(bag, "/tf", TFMessage(transforms=[tf]), t)
        for laser in calibration["lasers"]:
            path = row["scan_" + laser["name"]]
            if path:
                m = scan_message(laser, ns, read_scan(os.path.join(rec, path)), laser_hz)
                put(bag, "/%s/scan" % laser["name"], m, t)
        if row["image"]:
            put(bag, image_topic, image_message(os.path.join(rec, row["image"]), ns, raw_images),
                      t)
            put(bag, "/camera/camera_info", camera_info(calibration["camera"], ns), t)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("recording")
    parser.add_argument("out")
    parser.add_argument("--images", choices=["compressed", "raw"], default="compressed")
    parser.add_argument("--compression", choices=["none", "bz2", "lz4"], default="none")
    parser.add_argument("--no-index", action="store_true")
    args = parser.parse_args()
    if args.no_index:
        bag = rosbag.Bag(args.out, "w", compression=args.compression)
        write_bag(bag, args.recording, args.images == "raw")
        bag.flush()
        os._exit(0)  # without close(): no index, and the header's index position stays 0
    tmp = args.out + ".tmp-%d" % os.getpid()
    try:
        with rosbag.Bag(tmp, "w", compression=args.compression) as bag:
            write_bag(bag, args.recording, args.images == "raw")
        os.replace(tmp, args.out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


if __name__ == "__main__":
    main()
