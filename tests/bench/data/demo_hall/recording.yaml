# ctxmap recording; format described in docs/recording-format.md
format: ctxmap-recording
format_version: 1
name: demo_hall
frames:
  base: base_link
  odom: odom
units:
  length: m
  angle: rad
  time: ns
rates:
  laser_hz: 10
  camera_hz: 2
storage:
  scans: binary
  images: jpg
  jpeg_quality: 92
calibration:
  camera:
    name: camera
    width: 640
    height: 480
    fx: 381.3611496301472
    fy: 381.3611496301472
    cx: 319.5
    cy: 239.5
    distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}
    base_to_camera: {x: 0.3, y: 0, z: 1, roll: 0, pitch: 0.10471975511965978, yaw: 0}
  lasers:
    - name: laser_front_left
      base_to_laser: {x: 0.42, y: 0.27, z: 0.12, roll: 0, pitch: 0, yaw: 0.7853981633974483}
      angle_min: -2.356194490192345
      angle_max: 2.356194490192345
      angle_increment: 0.008726646259971648
      range_min: 0.05
      range_max: 25
    - name: laser_rear_right
      base_to_laser: {x: -0.42, y: -0.27, z: 0.12, roll: 0, pitch: 0, yaw: -2.356194490192345}
      angle_min: -2.356194490192345
      angle_max: 2.356194490192345
      angle_increment: 0.008726646259971648
      range_min: 0.05
      range_max: 25
