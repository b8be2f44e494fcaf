// Rotations as ROS messages carry them: unit quaternions {x, y, z, w}.

// R = Rz(yaw) Ry(pitch) Rx(roll), the recording format's convention.
export function quaternionFromRpy(roll, pitch, yaw) {
  const cr = Math.cos(roll / 2), sr = Math.sin(roll / 2);
  const cp = Math.cos(pitch / 2), sp = Math.sin(pitch / 2);
  const cy = Math.cos(yaw / 2), sy = Math.sin(yaw / 2);
  return {
    x: sr * cp * cy - cr * sp * sy,
    y: cr * sp * cy + sr * cp * sy,
    z: cr * cp * sy - sr * sp * cy,
    w: cr * cp * cy + sr * sp * sy,
  };
}

// The optical frame (z forward, x right, y down) in the camera body frame (x forward, z up):
// its axes are x = -y_body, y = -z_body, z = x_body.
export const OPTICAL_IN_BODY = { x: -0.5, y: 0.5, z: -0.5, w: 0.5 };

// {sec, nanosec} of a nanosecond stamp (BigInt), nanosec in [0, 1e9) as builtin_interfaces/Time.
export function rosTime(stampNs) {
  let sec = stampNs / 1000000000n;
  let nanosec = stampNs % 1000000000n;
  if (nanosec < 0n) (nanosec += 1000000000n), (sec -= 1n);
  return { sec: Number(sec), nanosec: Number(nanosec) };
}

export function stampNs(time) {
  return BigInt(time.sec) * 1000000000n + BigInt(time.nanosec ?? time.nsec);
}
