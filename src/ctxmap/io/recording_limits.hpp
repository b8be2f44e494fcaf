#pragma once
// Plausibility limits of the recording format (docs/recording-format.md): values past them are
// corruption, not data, and Recording::open rejects them naming file, line and field.

namespace ctxmap::io {

// The largest magnitude a recording may give any pose coordinate (odometry in frames.csv, ground
// truth in gt/poses.csv and gt/objects.yaml: metres and radians) or calibration value. Far beyond
// any building, focal length or laser range, and small enough that the stages' arithmetic on it
// (grids, squared distances) stays finite: a 1e300 from a broken converter is rejected on open.
inline constexpr double kMaxMagnitude = 1e6;
inline constexpr int kMaxImageSide = 65535;                 // [px], JPEG's limit
inline constexpr double kMaxScanAngle = 6.283185307179587;  // [rad] one turn (2 pi, rounded up)
inline constexpr int kMaxBeams = 1'000'000;                 // per laser scan

}  // namespace ctxmap::io
