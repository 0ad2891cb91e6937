#include "labmm/drivers/linux/pty_pair.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace labmm::drivers::linux {

namespace rt = core::runtime;

namespace {

rt::IoResult io_result(ssize_t n) {
  if (n > 0) return {static_cast<std::size_t>(n), rt::IoStatus::kOk};
  if (n == 0) return {0, rt::IoStatus::kClosed};
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
    return {0, rt::IoStatus::kWouldBlock};
  }
  // EIO on a master means no slave is open; ours always is, so it is a real failure.
  return {0, rt::IoStatus::kError};
}

}  // namespace

std::unique_ptr<PtyPair> PtyPair::open(std::string& error) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0) {
    error = std::string("posix_openpt: ") + std::strerror(errno);
    return nullptr;
  }
  std::array<char, 128> name{};
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, name.data(), name.size()) != 0) {
    error = std::string("cannot unlock the pty: ") + std::strerror(errno);
    ::close(master);
    return nullptr;
  }
  const int slave = ::open(name.data(), O_RDWR | O_NOCTTY);
  if (slave < 0) {
    error = std::string("cannot open ") + name.data() + ": " + std::strerror(errno);
    ::close(master);
    return nullptr;
  }
  termios tio{};
  if (::tcgetattr(slave, &tio) == 0) {
    ::cfmakeraw(&tio);
    ::tcsetattr(slave, TCSANOW, &tio);
  }
  const int flags = ::fcntl(master, F_GETFL);
  ::fcntl(master, F_SETFL, flags | O_NONBLOCK);
  return std::unique_ptr<PtyPair>(new PtyPair(master, slave, name.data()));
}

PtyPair::PtyPair(int master_fd, int slave_fd, std::string slave_path)
    : master_fd_(master_fd), slave_fd_(slave_fd), slave_path_(std::move(slave_path)) {}

PtyPair::~PtyPair() {
  close();
}

void PtyPair::close() {
  if (master_fd_ >= 0) ::close(master_fd_);
  if (slave_fd_ >= 0) ::close(slave_fd_);
  master_fd_ = -1;
  slave_fd_ = -1;
}

rt::IoResult PtyPair::read_some(std::span<std::byte> out) {
  if (master_fd_ < 0) return {0, rt::IoStatus::kClosed};
  if (out.empty()) return {0, rt::IoStatus::kOk};
  return io_result(::read(master_fd_, out.data(), out.size()));
}

rt::IoResult PtyPair::write_some(std::span<const std::byte> in) {
  if (master_fd_ < 0) return {0, rt::IoStatus::kClosed};
  if (in.empty()) return {0, rt::IoStatus::kOk};
  return io_result(::write(master_fd_, in.data(), in.size()));
}

bool PtyPair::wait_readable(int timeout_ms) const {
  if (master_fd_ < 0) return false;
  pollfd p{master_fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace labmm::drivers::linux
