#include "hal/linux/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>
#include <type_traits>

namespace fc::hal::linux_host {

using fc::protocol::CanAnyFrame;
using fc::protocol::CanFrame;

// The protocol header repeats the SocketCAN flags to stay platform-free; check them here.
static_assert(fc::protocol::kSocketCanEffFlag == CAN_EFF_FLAG);
static_assert(fc::protocol::kSocketCanRtrFlag == CAN_RTR_FLAG);

namespace {
constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(std::uint32_t));
// recvmmsg's timeout argument, passed by the waits only to have the kernel measure how long
// the call took (it writes back the time left, on CLOCK_MONOTONIC, after each frame when
// frames came). Long enough never to end a drain early (the kernel stops taking frames once
// it has run out); the wait itself is SO_RCVTIMEO's (recvmmsg checks its timeout only after a
// frame).
constexpr time_t kElapsedProbeSeconds = 3600;

std::uint64_t clock_us(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

// A classic frame goes out as a struct can_frame (CAN_MTU bytes), an FD frame as a
// struct canfd_frame (CANFD_MTU); both fit the canfd_frame buffer (same header layout).
// Returns the number of bytes to write. The CanAnyFrame send_batch refuses classic lengths
// above 8 and invalid FD lengths before; the clamp is for a CanFrame with dlc > 8.
std::size_t to_linux(const CanAnyFrame& in, canfd_frame& out) {
  std::memset(&out, 0, sizeof(out));
  out.can_id = in.extended ? ((in.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (in.id & CAN_SFF_MASK);
  if (!in.fd) {
    out.len = in.length <= CAN_MAX_DLEN ? in.length : CAN_MAX_DLEN;
    std::memcpy(out.data, in.data.data(), CAN_MAX_DLEN);
    return CAN_MTU;
  }
  out.len = in.length <= CANFD_MAX_DLEN ? in.length : CANFD_MAX_DLEN;
  // CANFD_FDF marks the frame as CAN FD (the kernel sets it on every FD frame anyway).
  out.flags = static_cast<std::uint8_t>(CANFD_FDF | (in.bit_rate_switch ? CANFD_BRS : 0) |
                                        (in.error_state_indicator ? CANFD_ESI : 0));
  std::memcpy(out.data, in.data.data(), out.len);
  return CANFD_MTU;
}
}  // namespace

struct SocketCanBus::Scratch {
  std::array<mmsghdr, kMaxBatch> msgs;
  std::array<iovec, kMaxBatch> iov;
  std::array<canfd_frame, kMaxBatch> frames;
  std::array<std::array<unsigned char, kControlBytes>, kMaxBatch> control;
};
SocketCanBus::Scratch& SocketCanBus::scratch() {
  static_assert(sizeof(scratch_storage_) >= sizeof(Scratch) && alignof(Scratch) <= 16);
  return *std::launder(reinterpret_cast<Scratch*>(scratch_storage_.data())); }

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  receive_buffer_bytes_ = 0;
}

bool SocketCanBus::open(const SocketCanOptions& options) {
  close();
  new (scratch_storage_.data()) Scratch{};
  fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd_ < 0) {
    last_error_ = "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no AF_CAN in this kernel?)";
    return false;
  }
  // Acceptance filters from the protocol's ID/mask pairs (an empty list receives nothing
  // with CAN_RAW_FILTER, so "no filters" keeps the kernel default: everything).
  if (options.filter_count > 0 && options.filters != nullptr) {
    std::array<can_filter, 8> f{};
    if (options.filter_count > f.size()) {
      last_error_ = "too many filters";
      close();
      return false;
    }
    for (std::size_t i = 0; i < options.filter_count; ++i) {
      f[i].can_id = fc::protocol::socketcan_filter_id(options.filters[i]);
      f[i].can_mask = fc::protocol::socketcan_filter_mask(options.filters[i]);
    }
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(),
                     static_cast<socklen_t>(options.filter_count * sizeof(can_filter))) != 0) {
      last_error_ = "setsockopt(CAN_RAW_FILTER) failed";
      close();
      return false;
    }
  }
  if (options.error_frames) {
    const can_err_mask_t mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                                CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
      last_error_ = "setsockopt(CAN_RAW_ERR_FILTER) failed";
      close();
      return false;
    }
  }
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) != 0) {
    last_error_ = "setsockopt(SO_TIMESTAMP) failed";
    close();
    return false;
  }
  have_rxq_ovfl_ = ::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) == 0;
  if (options.receive_buffer_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &options.receive_buffer_bytes, sizeof(int)) != 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int)) != 0) {
    last_error_ = "setsockopt(SO_RCVBUF) failed";
    close();
    return false;
  }
  // What the kernel made of it: SO_RCVBUF is clamped to rmem_max without an error.
  int rcvbuf = 0;
  socklen_t rcvbuf_len = sizeof(rcvbuf);
  if (::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, &rcvbuf_len) != 0) rcvbuf = 0;
  receive_buffer_bytes_ = rcvbuf;

  ifreq ifr{};
  std::strncpy(ifr.ifr_name, options.interface_name, IFNAMSIZ - 1);
  const unsigned index = ::if_nametoindex(options.interface_name);
  if (index == 0) {
    last_error_ = "no such interface";
    close();
    return false;
  }
  fd_frames_ = false;
  if (options.fd_frames) {
    // The kernel accepts CAN_RAW_FD_FRAMES on any interface but refuses FD writes where the
    // MTU is CAN_MTU; find out now rather than at the first send.
    if (::ioctl(fd_, SIOCGIFMTU, &ifr) != 0 || ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      last_error_ = "interface is not CAN FD capable (MTU is not CANFD_MTU)";
      close();
      return false;
    }
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) {
      last_error_ = "setsockopt(CAN_RAW_FD_FRAMES) failed";
      close();
      return false;
    }
    fd_frames_ = true;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    last_error_ = "bind() failed";
    close();
    return false;
  }
  // SO_TIMESTAMP stamps in CLOCK_REALTIME; the offset converts to CLOCK_MONOTONIC.
  const std::uint64_t m0 = clock_us(CLOCK_MONOTONIC);
  const std::uint64_t r = clock_us(CLOCK_REALTIME);
  const std::uint64_t m1 = clock_us(CLOCK_MONOTONIC);
  realtime_minus_monotonic_us_ = static_cast<std::int64_t>(r) - static_cast<std::int64_t>((m0 + m1) / 2U);
  state_ = CanBusState::kActive;
  errors_ = {};
  counters_ = {};
  receive_timeout_us_ = 0;
  pending_head_ = pending_count_ = 0;
  return true;
}

std::uint64_t SocketCanBus::now_us() {
  ++counters_.syscalls;
  return clock_us(CLOCK_MONOTONIC);
}

CanErrorCounters SocketCanBus::error_counters() const { return errors_; }

bool SocketCanBus::try_send(const CanFrame& frame) { return send_batch(&frame, 1) == 1; }

std::size_t SocketCanBus::send_batch(const CanFrame* frames, std::size_t count) {
  if (fd_ < 0 || count == 0) return 0;
  if (count > kMaxBatch) count = kMaxBatch;
  Scratch& s = scratch();
  std::size_t valid = 0;
  while (valid < count && frames[valid].dlc <= CAN_MAX_DLEN) {
    s.iov[valid].iov_base = &s.frames[valid];
    s.iov[valid].iov_len = to_linux(fc::protocol::to_any(frames[valid]), s.frames[valid]);
    ++valid;
  }
  if (valid < count) {
    // A DLC above 8 is refused, not cut to 8 bytes; the frames after it are not attempted.
    ++counters_.tx_invalid;
    errors_.transmit_rejections += static_cast<std::uint32_t>(count - valid);
  }
  return valid == 0 ? 0 : send_prepared(valid);
}

std::size_t SocketCanBus::send_batch(const CanAnyFrame* frames, std::size_t count) {
  if (fd_ < 0 || count == 0) return 0;
  if (count > kMaxBatch) count = kMaxBatch;
  Scratch& s = scratch();
  const auto sendable = [this](const CanAnyFrame& f) {
    return f.fd ? fd_frames_ && fc::protocol::is_valid_fd_length(f.length) : f.length <= CAN_MAX_DLEN;
  };
  std::size_t valid = 0;
  while (valid < count && sendable(frames[valid])) {
    s.iov[valid].iov_base = &s.frames[valid];
    s.iov[valid].iov_len = to_linux(frames[valid], s.frames[valid]);
    ++valid;
  }
  if (valid < count) {
    // The invalid frame, and the ones after it: not sent (not attempted, so not invalid).
    ++counters_.tx_invalid;
    errors_.transmit_rejections += static_cast<std::uint32_t>(count - valid);
  }
  return valid == 0 ? 0 : send_prepared(valid);
}

// Sends scratch frames 0..count-1 (iov already filled) with as few sendmmsg calls as the
// kernel allows; a refusal (queue full) ends the batch.
std::size_t SocketCanBus::send_prepared(std::size_t count) {
  Scratch& s = scratch();
  for (std::size_t i = 0; i < count; ++i) {
    std::memset(&s.msgs[i], 0, sizeof(mmsghdr));
    s.msgs[i].msg_hdr.msg_iov = &s.iov[i];
    s.msgs[i].msg_hdr.msg_iovlen = 1;
  }
  std::size_t sent = 0;
  bool network_down_retried = false;
  while (sent < count) {
    ++counters_.syscalls;
    const int n = ::sendmmsg(fd_, &s.msgs[sent], static_cast<unsigned>(count - sent), MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      if (network_down_retried) ++counters_.network_down_reports;  // it was the report, not a down
      network_down_retried = false;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // ENETDOWN: the interface is down, or was (the socket's one-time report, which the kernel
    // hands to whichever call comes first): once more tells the two apart.
    if (n < 0 && errno == ENETDOWN && !network_down_retried) {
      network_down_retried = true;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
      ++counters_.tx_would_block;
    } else {
      ++counters_.tx_errors;
      if (n < 0 && errno == ENETDOWN) ++counters_.tx_network_down;
    }
    break;
  }
  counters_.frames_tx += sent;
  errors_.transmit_rejections += static_cast<std::uint32_t>(count - sent);
  return sent;
}

bool SocketCanBus::try_receive(CanFrame& frame, std::uint64_t& timestamp_us) {
  if (pending_count_ == 0) {
    pending_head_ = 0;
    pending_count_ = receive_classic(pending_.data(), pending_ts_.data(), kMaxBatch, MSG_DONTWAIT);
    if (pending_count_ == 0) return false;
  }
  frame = pending_[pending_head_];
  timestamp_us = pending_ts_[pending_head_];
  ++pending_head_;
  --pending_count_;
  return true;
}

template <typename Frame>
std::size_t SocketCanBus::take_pending(Frame* frames, std::uint64_t* timestamps_us, std::size_t max) {
  std::size_t n = 0;
  for (; pending_count_ > 0 && n < max; ++n, ++pending_head_, --pending_count_) {
    if constexpr (std::is_same_v<Frame, CanFrame>) {
      frames[n] = pending_[pending_head_];
    } else {
      frames[n] = fc::protocol::to_any(pending_[pending_head_]);
    }
    timestamps_us[n] = pending_ts_[pending_head_];
  }
  return n;
}

std::size_t SocketCanBus::receive_batch(CanFrame* frames, std::uint64_t* timestamps_us, std::size_t max) {
  const std::size_t n = take_pending(frames, timestamps_us, max);
  return n < max ? n + receive_classic(frames + n, timestamps_us + n, max - n, MSG_DONTWAIT) : n;
}

std::size_t SocketCanBus::receive_batch(CanAnyFrame* frames, std::uint64_t* timestamps_us, std::size_t max) {
  const std::size_t n = take_pending(frames, timestamps_us, max);
  return n < max ? n + receive_into(frames + n, timestamps_us + n, max - n, MSG_DONTWAIT) : n;
}

// Waits until a recvmmsg brings frames for the caller or the time is up. The first wait is
// one setsockopt (only when the timeout changed) and one recvmmsg. When what came holds no
// frame for the caller, the kernel's measure of that recvmmsg gives the time left, and a
// clock read the deadline; every further wait is one setsockopt, one recvmmsg and one
// clock read against that deadline.
template <typename Receive>
std::size_t SocketCanBus::wait_for_frames(std::uint32_t timeout_us, Receive&& receive) {
  if (fd_ < 0) return 0;
  std::uint32_t wait_us = timeout_us;
  bool have_deadline = false;
  std::uint64_t deadline_us = 0;
  for (;;) {
    if (!set_receive_timeout(wait_us)) return 0;
    ReadOutcome outcome = ReadOutcome::kNothing;
    std::uint64_t elapsed_us = 0;
    const std::size_t n = receive(outcome, elapsed_us);
    if (n > 0 || outcome == ReadOutcome::kError) return n;
    if (outcome == ReadOutcome::kNothing) break;  // SO_RCVTIMEO expired
    // Frames, none for the caller (error, FD on a classic call, remote, odd size): wait on.
    std::uint64_t left_us = 0;
    if (!have_deadline) {
      if (elapsed_us >= wait_us) break;
      left_us = wait_us - elapsed_us;
      deadline_us = now_us() + left_us;
      have_deadline = true;
    } else {
      const std::uint64_t now = now_us();
      if (now >= deadline_us) break;
      left_us = deadline_us - now;
    }
    wait_us = static_cast<std::uint32_t>(left_us);  // <= timeout_us
  }
  ++counters_.wait_timeouts;
  return 0;
}

std::size_t SocketCanBus::receive_batch_wait(CanAnyFrame* frames, std::uint64_t* timestamps_us, std::size_t max,
                                             std::uint32_t timeout_us) {
  if (pending_count_ > 0) return receive_batch(frames, timestamps_us, max);
  if (max == 0) return 0;
  return wait_for_frames(timeout_us, [&](ReadOutcome& outcome, std::uint64_t& elapsed_us) {
    return receive_into(frames, timestamps_us, max, MSG_WAITFORONE, &outcome, &elapsed_us);
  });
}

// A classic receive call: reads frames of either format, hands out the classic ones.
std::size_t SocketCanBus::receive_classic(CanFrame* frames, std::uint64_t* timestamps_us, std::size_t max, int flags,
                                          ReadOutcome* outcome, std::uint64_t* elapsed_us) {
  if (max > kMaxBatch) max = kMaxBatch;
  const std::size_t n = receive_into(any_scratch_.data(), timestamps_us, max, flags, outcome, elapsed_us);
  std::size_t out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!fc::protocol::to_classic(any_scratch_[i], frames[out])) {
      ++counters_.rx_fd_dropped;
      --counters_.frames_rx;
      continue;
    }
    timestamps_us[out] = timestamps_us[i];
    ++out;
  }
  return out;
}

bool SocketCanBus::set_receive_timeout(std::uint32_t timeout_us) {
  if (timeout_us == 0) timeout_us = 1;  // 0 would mean "forever" to the kernel
  if (timeout_us == receive_timeout_us_) return true;
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout_us / 1'000'000U);
  tv.tv_usec = static_cast<suseconds_t>(timeout_us % 1'000'000U);
  ++counters_.syscalls;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv)) != 0) return false;
  receive_timeout_us_ = timeout_us;
  return true;
}

std::size_t SocketCanBus::receive_batch_wait(CanFrame* frames, std::uint64_t* timestamps_us, std::size_t max,
                                             std::uint32_t timeout_us) {
  if (pending_count_ > 0) return receive_batch(frames, timestamps_us, max);
  if (max == 0) return 0;
  return wait_for_frames(timeout_us, [&](ReadOutcome& outcome, std::uint64_t& elapsed_us) {
    return receive_classic(frames, timestamps_us, max, MSG_WAITFORONE, &outcome, &elapsed_us);
  });
}

bool SocketCanBus::wait_readable(std::uint32_t timeout_us) {
  if (pending_count_ > 0) return true;
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  ++counters_.syscalls;
  const int r = ::poll(&p, 1, static_cast<int>((timeout_us + 999U) / 1000U));
  if (r <= 0) {
    ++counters_.wait_timeouts;
    return false;
  }
  // A pending error makes poll() return at once until it is taken.
  if ((p.revents & POLLERR) != 0) take_socket_error();
  return (p.revents & POLLIN) != 0;
}

bool SocketCanBus::take_socket_error() {
  if (fd_ < 0) return false;
  int error = 0;
  socklen_t length = sizeof(error);
  ++counters_.syscalls;
  if (::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length) != 0 || error == 0) return false;
  if (error == ENETDOWN) {
    ++counters_.network_down_reports;
  } else {
    ++counters_.rx_errors;
  }
  return true;
}

std::size_t SocketCanBus::receive_into(CanAnyFrame* frames, std::uint64_t* timestamps_us, std::size_t max, int flags,
                                       ReadOutcome* outcome, std::uint64_t* elapsed_us) {
  if (outcome != nullptr) *outcome = ReadOutcome::kNothing;
  if (fd_ < 0 || max == 0) return 0;
  Scratch& s = scratch();
  if (max > kMaxBatch) max = kMaxBatch;
  for (std::size_t i = 0; i < max; ++i) {
    s.iov[i].iov_base = &s.frames[i];
    s.iov[i].iov_len = sizeof(canfd_frame);
    std::memset(&s.msgs[i], 0, sizeof(mmsghdr));
    s.msgs[i].msg_hdr.msg_iov = &s.iov[i];
    s.msgs[i].msg_hdr.msg_iovlen = 1;
    s.msgs[i].msg_hdr.msg_control = s.control[i].data();
    s.msgs[i].msg_hdr.msg_controllen = kControlBytes;
  }
  int n = -1;
  timespec probe{};
  bool network_down_taken = false;
  for (;;) {
    probe.tv_sec = kElapsedProbeSeconds;
    probe.tv_nsec = 0;
    ++counters_.syscalls;
    n = ::recvmmsg(fd_, s.msgs.data(), static_cast<unsigned>(max), flags, elapsed_us != nullptr ? &probe : nullptr);
    if (n < 0 && errno == EINTR) continue;
    // The one-time report that the interface went down comes before any queued frame, also
    // after the interface is up again; the call proper (its frames, its wait) comes after it.
    if (n < 0 && errno == ENETDOWN && !network_down_taken) {
      network_down_taken = true;
      ++counters_.network_down_reports;
      continue;
    }
    break;
  }
  if (n <= 0) {
    const bool nothing = n == 0 || errno == EAGAIN || errno == EWOULDBLOCK;
    if (!nothing) ++counters_.rx_errors;
    if (outcome != nullptr) *outcome = nothing ? ReadOutcome::kNothing : ReadOutcome::kError;
    return 0;
  }
  if (outcome != nullptr) *outcome = ReadOutcome::kFrames;
  if (elapsed_us != nullptr) {
    // The kernel wrote back the time left of kElapsedProbeSeconds at its last frame.
    const std::int64_t left_ns = static_cast<std::int64_t>(probe.tv_sec) * 1'000'000'000 + probe.tv_nsec;
    const std::int64_t used_ns = static_cast<std::int64_t>(kElapsedProbeSeconds) * 1'000'000'000 - left_ns;
    *elapsed_us = used_ns > 0 ? static_cast<std::uint64_t>(used_ns + 999) / 1000U : 0U;
  }
  std::uint64_t fallback_now = 0;
  std::size_t out = 0;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    msghdr& h = s.msgs[k].msg_hdr;  // not const: glibc's CMSG_NXTHDR takes a msghdr*
    std::uint64_t ts = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
        const std::int64_t rt = static_cast<std::int64_t>(tv.tv_sec) * 1'000'000 + tv.tv_usec;
        ts = static_cast<std::uint64_t>(rt - realtime_minus_monotonic_us_);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        if (drops != last_rxq_ovfl_) {
          counters_.rx_kernel_drops += static_cast<std::uint32_t>(drops - last_rxq_ovfl_);
          errors_.receive_overruns += static_cast<std::uint32_t>(drops - last_rxq_ovfl_);
          last_rxq_ovfl_ = drops;
        }
      }
    }
    const bool is_fd = s.msgs[k].msg_len == CANFD_MTU;
    if (!is_fd && s.msgs[k].msg_len != CAN_MTU) {
      ++counters_.rx_unexpected_size;
      continue;
    }
    const canfd_frame& cf = s.frames[k];
    if ((cf.can_id & CAN_ERR_FLAG) != 0U) {
      ++counters_.error_frames;
      handle_error_frame(cf.can_id, cf.data);
      continue;
    }
    if ((cf.can_id & CAN_RTR_FLAG) != 0U) {
      ++counters_.rtr_frames;
      continue;
    }
    if (ts == 0) {
      if (fallback_now == 0) fallback_now = now_us();
      ts = fallback_now;
    }
    CanAnyFrame& f = frames[out];
    f.extended = (cf.can_id & CAN_EFF_FLAG) != 0U;
    f.id = f.extended ? (cf.can_id & CAN_EFF_MASK) : (cf.can_id & CAN_SFF_MASK);
    f.fd = is_fd;
    f.bit_rate_switch = is_fd && (cf.flags & CANFD_BRS) != 0;
    f.error_state_indicator = is_fd && (cf.flags & CANFD_ESI) != 0;
    const std::uint8_t max_len = is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
    f.length = cf.len <= max_len ? cf.len : max_len;
    f.data = {};
    std::memcpy(f.data.data(), cf.data, f.length);
    timestamps_us[out] = ts;
    ++out;
  }
  counters_.frames_rx += out;
  return out;
}

void SocketCanBus::handle_error_frame(std::uint32_t can_id, const std::uint8_t* data) {
  // linux/can/error.h: data[1] controller status, data[6]/[7] TEC/REC (CAN_ERR_CNT).
  if ((can_id & CAN_ERR_PROT) != 0U) errors_.last_error_code = data[2] != 0 ? data[2] : 1;
  if ((can_id & CAN_ERR_CNT) != 0U) {
    errors_.transmit_errors = data[6];
    errors_.receive_errors = data[7];
  }
  if ((can_id & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t c = data[1];
    if ((c & CAN_ERR_CRTL_RX_OVERFLOW) != 0U || (c & CAN_ERR_CRTL_TX_OVERFLOW) != 0U) ++errors_.receive_overruns;
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      state_ = CanBusState::kPassive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
      state_ = CanBusState::kWarning;
    } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0U) {
      state_ = CanBusState::kActive;
    }
  }
  if ((can_id & CAN_ERR_BUSOFF) != 0U) state_ = CanBusState::kBusOff;
  if ((can_id & CAN_ERR_RESTARTED) != 0U) state_ = CanBusState::kActive;
}

}  // namespace fc::hal::linux_host
