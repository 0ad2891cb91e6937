#pragma once
// A 16-bit single-channel V4L2 capture: the depth stream of a RealSense D4xx on uvcvideo (pixel
// format Z16, 1 mm units by default) or a device that calls its 16-bit grey Y16. No
// librealsense: the kernel's UVC driver already exposes the depth as a V4L2 capture node.
//
// Streaming I/O with mmap'd buffers (REQBUFS / QUERYBUF / QBUF / DQBUF, STREAMON / STREAMOFF),
// the descriptor non-blocking and waited on with poll(), so next() never waits longer than its
// timeout. The frame keeps the driver's timestamp and sequence number: uvcvideo stamps the
// start of exposure on CLOCK_MONOTONIC (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | TSTAMP_SRC_SOE),
// which is what the colour stream's frames are paired against.
//
// open() allocates and maps; next() neither allocates nor locks (the frame views a mapped
// buffer, which is given back to the driver on the following next() or close()). Call next()
// from a driver thread: it waits in poll(). Every failure leaves a message naming the device and
// the call (`/dev/video2: VIDIOC_S_FMT: Invalid argument`).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace labmm::drivers::linux {

constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24);
}

// The two little-endian 16-bit formats accepted (values of <linux/videodev2.h>).
inline constexpr std::uint32_t kPixelFormatZ16 = fourcc('Z', '1', '6', ' ');
inline constexpr std::uint32_t kPixelFormatY16 = fourcc('Y', '1', '6', ' ');

// "Z16 " for kPixelFormatZ16; non-printable bytes as '?'.
std::string fourcc_text(std::uint32_t code);

struct V4l2DepthOptions {
  std::string device = "/dev/video2";
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;  // asked with VIDIOC_S_PARM when the driver supports it; 0: keep its rate
  // Preference order; the first the device lists in VIDIOC_ENUM_FMT is used.
  std::vector<std::uint32_t> formats{kPixelFormatZ16, kPixelFormatY16};
  int buffer_count = 4;  // requested; the driver may grant more (never fewer than 2 accepted)
};

// One dequeued frame, valid until the next next() or close().
struct V4l2DepthFrame {
  const std::uint16_t* data = nullptr;
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::int32_t stride_bytes = 0;
  std::uint32_t bytes_used = 0;
  std::uint32_t sequence = 0;    // the driver's frame counter; a gap means dropped frames
  std::int64_t stamp_ns = 0;     // the driver's timestamp
  bool monotonic_stamp = false;  // stamp_ns is on CLOCK_MONOTONIC
  // V4L2_BUF_FLAG_TSTAMP_SRC_SOE: stamp_ns is the start of exposure (uvcvideo); otherwise the
  // end of the frame (V4L2's default, vivid's), which the pairing with colour must allow for.
  bool start_of_exposure = false;
  bool error_flag = false;  // V4L2_BUF_FLAG_ERROR: the driver says the data may be corrupt
};

enum class V4l2Status : std::uint8_t {
  kOk,       // `frame` holds a new frame
  kTimeout,  // nothing within the timeout (or a truncated frame, dropped and counted)
  kError,    // the device failed (error() says how); close() and open() again
};

struct V4l2Stats {
  std::uint64_t frames = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t error_flagged = 0;  // frames the driver marked V4L2_BUF_FLAG_ERROR
  std::uint64_t sequence_gaps = 0;  // frames the driver dropped (gaps in its sequence)
  std::uint64_t short_frames = 0;   // bytesused below the image size: dropped (kTimeout)
};

class V4l2DepthCapture {
 public:
  explicit V4l2DepthCapture(V4l2DepthOptions options);
  ~V4l2DepthCapture();
  V4l2DepthCapture(const V4l2DepthCapture&) = delete;
  V4l2DepthCapture& operator=(const V4l2DepthCapture&) = delete;

  // open, QUERYCAP, ENUM_FMT, S_FMT (the size must be granted exactly: depth has to stay aligned
  // with the colour image), S_PARM, REQBUFS, QUERYBUF + mmap, QBUF, STREAMON. False on failure.
  bool open();
  // STREAMOFF, munmap, REQBUFS 0, close. Safe to call twice.
  void close();
  bool is_open() const { return fd_ >= 0; }

  // Gives the previous frame's buffer back, waits up to timeout_ms (0: do not wait) and
  // dequeues the next one.
  V4l2Status next(V4l2DepthFrame& frame, int timeout_ms);

  const std::string& error() const { return error_; }
  int last_errno() const { return last_errno_; }
  const V4l2Stats& stats() const { return stats_; }

  // What open() found and negotiated.
  const std::string& driver() const { return driver_; }
  const std::string& card() const { return card_; }
  const std::vector<std::uint32_t>& offered_formats() const { return offered_; }
  std::uint32_t pixel_format() const { return pixel_format_; }
  std::int32_t stride_bytes() const { return stride_bytes_; }
  std::uint32_t image_bytes() const { return image_bytes_; }
  double fps() const { return fps_; }  // the driver's frame rate after S_PARM (0: unknown)
  std::size_t buffer_count() const { return buffers_.size(); }

 private:
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  bool fail(const char* call, int err);
  bool fail_text(const std::string& text);
  bool negotiate_format();
  void set_frame_rate();
  bool map_buffers();
  bool requeue_held();

  V4l2DepthOptions options_;
  int fd_ = -1;
  bool streaming_ = false;
  int held_ = -1;  // index of the buffer the caller holds, -1 when none
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  std::vector<Buffer> buffers_;
  std::vector<std::uint32_t> offered_;
  std::string driver_;
  std::string card_;
  std::uint32_t pixel_format_ = 0;
  std::int32_t stride_bytes_ = 0;
  std::uint32_t image_bytes_ = 0;
  double fps_ = 0.0;
  std::string error_;
  int last_errno_ = 0;
  V4l2Stats stats_;
};

}  // namespace labmm::drivers::linux
