#include "labmm/drivers/linux/v4l2_depth_capture.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace labmm::drivers::linux {

static_assert(kPixelFormatZ16 == V4L2_PIX_FMT_Z16);
static_assert(kPixelFormatY16 == V4L2_PIX_FMT_Y16);

std::string fourcc_text(std::uint32_t code) {
  std::string s(4, '?');
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((code >> (8 * i)) & 0xFFu);
    if (c >= 0x20 && c < 0x7F) s[static_cast<std::size_t>(i)] = c;
  }
  return s;
}

namespace {

// ioctl retried on EINTR (a signal during a blocking driver call is not an error).
int xioctl(int fd, unsigned long request, void* arg) {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

std::string c_text(const std::uint8_t* bytes, std::size_t max) {
  std::size_t n = 0;
  while (n < max && bytes[n] != 0) ++n;
  return std::string(reinterpret_cast<const char*>(bytes), n);
}

}  // namespace

V4l2DepthCapture::V4l2DepthCapture(V4l2DepthOptions options) : options_(std::move(options)) {}

V4l2DepthCapture::~V4l2DepthCapture() {
  close();
}

bool V4l2DepthCapture::fail(const char* call, int err) {
  last_errno_ = err;
  error_ = options_.device + ": " + call + ": " + std::strerror(err);
  close();
  return false;
}

bool V4l2DepthCapture::fail_text(const std::string& text) {
  error_ = options_.device + ": " + text;
  close();
  return false;
}

bool V4l2DepthCapture::open() {
  close();
  error_.clear();
  last_errno_ = 0;
  stats_ = V4l2Stats{};
  have_sequence_ = false;
  if (options_.buffer_count < 2) return fail_text("buffer_count must be at least 2");
  fd_ = ::open(options_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("open", errno);

  ::v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) return fail("VIDIOC_QUERYCAP", errno);
  driver_ = c_text(cap.driver, sizeof(cap.driver));
  card_ = c_text(cap.card, sizeof(cap.card));
  // A multi-function driver lists all its nodes' capabilities in `capabilities`; this node's
  // own are in device_caps.
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    return fail_text("VIDIOC_QUERYCAP: '" + card_ + "' (" + driver_ +
                     ") is not a single-planar video capture device");
  }
  if ((caps & V4L2_CAP_STREAMING) == 0) {
    return fail_text("VIDIOC_QUERYCAP: '" + card_ + "' (" + driver_ + ") has no streaming I/O");
  }
  if (!negotiate_format()) return false;
  set_frame_rate();
  if (!map_buffers()) return false;

  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) return fail("VIDIOC_STREAMON", errno);
  streaming_ = true;
  return true;
}

bool V4l2DepthCapture::negotiate_format() {
  offered_.clear();
  for (std::uint32_t i = 0;; ++i) {
    ::v4l2_fmtdesc d{};
    d.index = i;
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_ENUM_FMT, &d) < 0) {
      if (errno == EINVAL) break;  // the end of the list
      return fail("VIDIOC_ENUM_FMT", errno);
    }
    offered_.push_back(d.pixelformat);
  }
  std::uint32_t chosen = 0;
  for (std::uint32_t want : options_.formats) {
    for (std::uint32_t have : offered_) {
      if (chosen == 0 && want == have) chosen = want;
    }
  }
  if (chosen == 0) {
    std::string wanted, listed;
    for (std::uint32_t f : options_.formats)
      wanted += (wanted.empty() ? "" : ", ") + fourcc_text(f);
    for (std::uint32_t f : offered_) listed += (listed.empty() ? "" : ", ") + fourcc_text(f);
    return fail_text("VIDIOC_ENUM_FMT: none of " + wanted + " offered (the device lists " +
                     (listed.empty() ? std::string("nothing") : listed) + ")");
  }

  ::v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = static_cast<std::uint32_t>(options_.width_px);
  f.fmt.pix.height = static_cast<std::uint32_t>(options_.height_px);
  f.fmt.pix.pixelformat = chosen;
  f.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &f) < 0) return fail("VIDIOC_S_FMT", errno);
  // The driver answers with what it granted: anything else than what was asked would put the
  // depth out of register with the colour image, so it is an error, not an adjustment.
  if (f.fmt.pix.pixelformat != chosen || static_cast<int>(f.fmt.pix.width) != options_.width_px ||
      static_cast<int>(f.fmt.pix.height) != options_.height_px) {
    return fail_text("VIDIOC_S_FMT: asked " + fourcc_text(chosen) + " " +
                     std::to_string(options_.width_px) + "x" + std::to_string(options_.height_px) +
                     ", the driver granted " + fourcc_text(f.fmt.pix.pixelformat) + " " +
                     std::to_string(f.fmt.pix.width) + "x" + std::to_string(f.fmt.pix.height));
  }
  if (f.fmt.pix.field != V4L2_FIELD_NONE && f.fmt.pix.field != V4L2_FIELD_ANY) {
    return fail_text("VIDIOC_S_FMT: the driver delivers interlaced fields, not frames");
  }
  const std::uint32_t min_stride = f.fmt.pix.width * 2;
  stride_bytes_ = static_cast<std::int32_t>(
      f.fmt.pix.bytesperline >= min_stride ? f.fmt.pix.bytesperline : min_stride);
  image_bytes_ = static_cast<std::uint32_t>(stride_bytes_) * f.fmt.pix.height;
  if (f.fmt.pix.sizeimage != 0 && f.fmt.pix.sizeimage < image_bytes_) {
    return fail_text("VIDIOC_S_FMT: sizeimage " + std::to_string(f.fmt.pix.sizeimage) +
                     " is smaller than " + std::to_string(image_bytes_) + " bytes");
  }
  pixel_format_ = chosen;
  return true;
}

void V4l2DepthCapture::set_frame_rate() {
  // Not fatal: a driver without V4L2_CAP_TIMEPERFRAME runs at its own rate, and the pairing
  // with colour works by timestamp whatever the rate.
  ::v4l2_streamparm p{};
  p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fps_ = 0.0;
  if (xioctl(fd_, VIDIOC_G_PARM, &p) < 0) return;
  if (options_.fps > 0.0 && (p.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
    p.parm.capture.timeperframe.numerator = 1000;
    p.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(options_.fps * 1000.0);
    if (xioctl(fd_, VIDIOC_S_PARM, &p) < 0) return;
  }
  const ::v4l2_fract t = p.parm.capture.timeperframe;
  if (t.numerator != 0) fps_ = static_cast<double>(t.denominator) / t.numerator;
}

bool V4l2DepthCapture::map_buffers() {
  ::v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(options_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) return fail("VIDIOC_REQBUFS", errno);
  if (req.count < 2) {
    return fail_text("VIDIOC_REQBUFS: the driver granted " + std::to_string(req.count) +
                     " buffer(s), at least 2 are needed");
  }
  buffers_.assign(req.count, Buffer{});
  for (std::uint32_t i = 0; i < req.count; ++i) {
    ::v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) return fail("VIDIOC_QUERYBUF", errno);
    if (b.length < image_bytes_) {
      return fail_text("VIDIOC_QUERYBUF: buffer " + std::to_string(i) + " holds " +
                       std::to_string(b.length) + " bytes, a frame needs " +
                       std::to_string(image_bytes_));
    }
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail("mmap", errno);
    buffers_[i] = Buffer{p, b.length};
    if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) return fail("VIDIOC_QBUF", errno);
  }
  return true;
}

bool V4l2DepthCapture::requeue_held() {
  if (held_ < 0) return true;
  ::v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = static_cast<std::uint32_t>(held_);
  held_ = -1;
  if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) {
    last_errno_ = errno;
    error_ = options_.device + ": VIDIOC_QBUF: " + std::strerror(last_errno_);
    return false;
  }
  return true;
}

V4l2Status V4l2DepthCapture::next(V4l2DepthFrame& frame, int timeout_ms) {
  if (fd_ < 0 || !streaming_) {
    if (error_.empty()) error_ = options_.device + ": not open";
    return V4l2Status::kError;
  }
  if (!requeue_held()) return V4l2Status::kError;
  ::pollfd pfd{fd_, POLLIN, 0};
  int r = 0;
  do {
    r = ::poll(&pfd, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r < 0) {
    last_errno_ = errno;
    error_ = options_.device + ": poll: " + std::strerror(last_errno_);
    return V4l2Status::kError;
  }
  if (r == 0) {
    ++stats_.timeouts;
    return V4l2Status::kTimeout;
  }
  if ((pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && (pfd.revents & POLLIN) == 0) {
    // uvcvideo reports an unplugged camera this way (and vb2 a stream that stopped).
    error_ = options_.device + ": poll: the device reports an error (unplugged or stopped)";
    return V4l2Status::kError;
  }
  ::v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
    if (errno == EAGAIN) {
      ++stats_.timeouts;
      return V4l2Status::kTimeout;
    }
    last_errno_ = errno;
    error_ = options_.device + ": VIDIOC_DQBUF: " + std::strerror(last_errno_);
    return V4l2Status::kError;
  }
  held_ = static_cast<int>(b.index);
  if (b.bytesused != 0 && b.bytesused < image_bytes_) {
    // A truncated frame (a USB transfer cut short): dropped and counted, never read past its
    // data; the caller sees no frame this time, as after a timeout.
    ++stats_.short_frames;
    return requeue_held() ? V4l2Status::kTimeout : V4l2Status::kError;
  }
  if (have_sequence_ && b.sequence > last_sequence_ + 1) {  // (a driver restarting at 0: no gap)
    stats_.sequence_gaps += b.sequence - last_sequence_ - 1;
  }
  have_sequence_ = true;
  last_sequence_ = b.sequence;
  ++stats_.frames;
  frame.data = static_cast<const std::uint16_t*>(buffers_[b.index].start);
  frame.width = options_.width_px;
  frame.height = options_.height_px;
  frame.stride_bytes = stride_bytes_;
  frame.bytes_used = b.bytesused == 0 ? image_bytes_ : b.bytesused;
  frame.sequence = b.sequence;
  frame.stamp_ns = static_cast<std::int64_t>(b.timestamp.tv_sec) * 1'000'000'000 +
                   static_cast<std::int64_t>(b.timestamp.tv_usec) * 1000;
  frame.monotonic_stamp =
      (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  frame.start_of_exposure =
      (b.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
  frame.error_flag = (b.flags & V4L2_BUF_FLAG_ERROR) != 0;
  if (frame.error_flag) ++stats_.error_flagged;
  return V4l2Status::kOk;
}

void V4l2DepthCapture::close() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);  // also takes every buffer back from the driver
  }
  streaming_ = false;
  held_ = -1;
  for (Buffer& b : buffers_) {
    if (b.start != nullptr) ::munmap(b.start, b.length);
  }
  const bool had_buffers = !buffers_.empty();
  buffers_.clear();
  if (fd_ >= 0) {
    if (had_buffers) {
      ::v4l2_requestbuffers req{};
      req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      req.memory = V4L2_MEMORY_MMAP;
      xioctl(fd_, VIDIOC_REQBUFS, &req);  // count 0: frees the driver's buffers
    }
    ::close(fd_);
  }
  fd_ = -1;
}

}  // namespace labmm::drivers::linux
