#pragma once
// Perception topic payloads (owned by core/vision's area). Trivially copyable, units in names.
// Poses are the object frame (origin at the template's centre, x toward the middle of its right
// edge, y toward the middle of its top edge, z = x × y out of the cover) in the camera's optical
// frame (x right, y down, z forward).
#include <array>
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

enum class PerceptionState : std::uint8_t {
  kSearching,  // no object: full detections until one passes the gates
  kTracking,   // following a detected object frame to frame
  kLost,       // the last frame lost the object (occlusion, left the view); re-detecting
};

struct ObjectPoseMsg {
  std::int64_t stamp_ns = 0;         // the camera frame's stamp
  std::uint64_t frame_sequence = 0;  // the camera frame's sequence number
  PerceptionState state = PerceptionState::kSearching;
  bool detected = false;         // false: the fields below are stale or zero
  bool has_pose = false;         // false: detected in the image but no metric pose
  std::uint8_t pose_method = 0;  // labmm::core::vision::PoseMethod
  std::int32_t template_id = -1;
  std::array<double, 3> t_m{};          // object origin in the camera optical frame
  std::array<double, 4> q_xyzw{};       // object orientation in the camera optical frame
  std::array<double, 3> rpy_deg{};      // R = Rz(yaw)·Ry(pitch)·Rx(roll)
  std::array<double, 9> h_row_major{};  // template pixels → image pixels
  std::array<double, 8> corners_px{};   // (0,0) (w−1,0) (w−1,h−1) (0,h−1) mapped, x y each
  std::int32_t inliers = 0;
  double confidence = 0.0;      // 0..1
  std::int64_t latency_ns = 0;  // frame in → pose out, as measured by the caller
};

static_assert(std::is_trivially_copyable_v<ObjectPoseMsg>);

}  // namespace labmm::core::runtime
