// SocketCAN (Linux CAN_RAW) implementation of fc::hal::CanBus, for the SIL nodes.
//
// One raw socket bound to one interface (vcan0 in the SIL), with:
//  - kernel acceptance filters (CAN_RAW_FILTER) built from the protocol's
//    AcceptanceFilter{id, mask} (firmware/protocol/dronecan_id.hpp), so a node's socket
//    receives only the frames it consumes (error frames come through CAN_RAW_ERR_FILTER);
//  - error frames mapped to CanBusState and CanErrorCounters (never handed to the caller);
//  - receive timestamps from SO_TIMESTAMP (stamped by the kernel when the frame is queued,
//    no extra system call), converted to CLOCK_MONOTONIC microseconds with the
//    realtime-monotonic offset measured at open(); CLOCK_MONOTONIC at read as fallback;
//  - SO_RXQ_OVFL: frames the kernel dropped because this socket's queue was full;
//  - batch calls (sendmmsg / recvmmsg) and blocking waits with a timeout for lockstep;
//  - optionally CAN FD (CAN_RAW_FD_FRAMES, on an interface whose MTU is CANFD_MTU): then
//    the CanAnyFrame calls send and receive both formats; the classic calls still see
//    classic frames only (an FD frame reaching them is counted and dropped).
// Every system call the object makes is counted (syscalls()).
//
// The socket is blocking at the file level; every call except the *_wait ones passes
// MSG_DONTWAIT, so try_send / try_receive / send_batch / receive_batch never block. The
// waits use poll() (wait_readable) or recvmmsg(MSG_WAITFORONE) with SO_RCVTIMEO
// (receive_batch_wait: one system call to wait and drain; more only when what arrived
// holds no frame for the caller, see there).
//
// No heap after open(): every message header, iovec and control buffer is a member.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "hal/interfaces/can_bus.hpp"

namespace fc::hal::linux_host {

struct SocketCanOptions {
  const char* interface_name = "vcan0";
  /// Kernel acceptance filters; none = receive every data frame.
  const fc::protocol::AcceptanceFilter* filters = nullptr;
  std::size_t filter_count = 0;
  /// Receive error frames (mapped to state()/error_counters()).
  bool error_frames = true;
  /// Send and receive CAN FD frames as well (open() fails if the interface cannot).
  bool fd_frames = false;
  /// Socket receive buffer in bytes (SO_RCVBUFFORCE when privileged, else SO_RCVBUF, which
  /// the kernel silently clamps to net.core.rmem_max); 0 keeps the kernel default. What the
  /// kernel actually set: SocketCanBus::receive_buffer_bytes().
  int receive_buffer_bytes = 0;
};

struct SocketCanCounters {
  std::uint64_t syscalls = 0;          ///< every system call made after open()
  std::uint64_t frames_tx = 0;         ///< frames the kernel accepted
  std::uint64_t frames_rx = 0;         ///< data frames handed to the caller
  std::uint64_t error_frames = 0;      ///< error frames received (not handed out)
  std::uint64_t tx_would_block = 0;    ///< sends refused (EAGAIN/ENOBUFS)
  std::uint64_t tx_errors = 0;         ///< other send errors
  std::uint64_t tx_network_down = 0;   ///< of tx_errors: sends refused (ENETDOWN) because the interface is down
  /// The kernel's one-time report that the interface went down (ip link set down: the socket's
  /// pending error ENETDOWN), taken by a receive, take_socket_error() or a send that then went
  /// out. The call that meets it tries again at once, so the report costs no frame and no wait;
  /// it would otherwise fail the first send or receive after the interface is up again.
  std::uint64_t network_down_reports = 0;
  std::uint64_t rx_errors = 0;         ///< receive errors other than EAGAIN / timeout
  std::uint64_t rx_kernel_drops = 0;   ///< SO_RXQ_OVFL: frames the socket queue lost
  std::uint64_t rx_unexpected_size = 0;  ///< reads of neither CAN_MTU nor CANFD_MTU bytes
  std::uint64_t rx_fd_dropped = 0;     ///< FD frames that reached a classic receive call (dropped)
  std::uint64_t tx_invalid = 0;        ///< frames refused before the kernel (FD without fd_frames, bad length)
                                       ///< (one per refused batch: the frames after it are not attempted)
  std::uint64_t rtr_frames = 0;        ///< remote frames received (dropped)
  std::uint64_t wait_timeouts = 0;     ///< waits that ended without a frame because the timeout expired
};

class SocketCanBus {
 public:
  static constexpr std::size_t kMaxBatch = 64;

  SocketCanBus() = default;
  ~SocketCanBus();
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  // Not movable either: the message headers in scratch_storage_ point into the object.
  SocketCanBus(SocketCanBus&&) = delete;
  SocketCanBus& operator=(SocketCanBus&&) = delete;

  /// Opens and binds the socket. Returns false (errno-style message in last_error()) on failure.
  bool open(const SocketCanOptions& options);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const char* last_error() const { return last_error_; }
  /// The socket receive buffer as getsockopt(SO_RCVBUF) reported it after open() (the kernel
  /// default, or what it made of SocketCanOptions::receive_buffer_bytes: clamped to
  /// net.core.rmem_max when SO_RCVBUFFORCE was refused, then doubled for its bookkeeping
  /// overhead). 0 when closed or unknown.
  int receive_buffer_bytes() const { return receive_buffer_bytes_; }

  // --- fc::hal::CanBus -----------------------------------------------------------
  bool try_send(const fc::protocol::CanFrame& frame);
  /// Pops from an internal batch, refilled with one non-blocking recvmmsg when empty.
  bool try_receive(fc::protocol::CanFrame& frame, std::uint64_t& timestamp_us);
  CanBusState state() const { return state_; }
  CanErrorCounters error_counters() const;

  // --- Batches and waits ------------------------------------------------------------
  /// One sendmmsg for all frames, in order. Returns how many the kernel took.
  std::size_t send_batch(const fc::protocol::CanFrame* frames, std::size_t count);
  /// The same for frames of either format (FD frames need fd_frames; each FD length must
  /// be a valid CAN FD length, each classic length 0..8). Stops at the first invalid frame:
  /// the frames before it are sent, it is counted in tx_invalid, and it and the frames after
  /// it (not attempted) in error_counters().transmit_rejections.
  std::size_t send_batch(const fc::protocol::CanAnyFrame* frames, std::size_t count);
  /// One non-blocking recvmmsg (frames waiting in the internal try_receive batch first).
  /// Returns the number of data frames written (error frames are consumed).
  std::size_t receive_batch(fc::protocol::CanFrame* frames, std::uint64_t* timestamps_us, std::size_t max);
  /// Waits up to timeout_us for at least one classic data frame, then takes what is queued,
  /// in one recvmmsg(MSG_WAITFORONE) (SO_RCVTIMEO, set only when the timeout changes).
  /// Returns 0 only when the timeout expired (counted in wait_timeouts) or on a receive
  /// error (rx_errors). When what arrived holds no frame for the caller (only error frames,
  /// FD frames, which a classic call drops, remote frames or reads of an unexpected size),
  /// it waits again for the rest of the time: the time the first recvmmsg took is measured
  /// by the kernel (CLOCK_MONOTONIC, through recvmmsg's timeout argument), every later one
  /// with one clock read; each such extra recvmmsg, setsockopt(SO_RCVTIMEO) and clock read
  /// is counted in syscalls.
  std::size_t receive_batch_wait(fc::protocol::CanFrame* frames, std::uint64_t* timestamps_us, std::size_t max,
                                 std::uint32_t timeout_us);
  /// Both formats (with fd_frames; without, only classic frames arrive). Same semantics:
  /// waits on through error frames (and remote frames) for a data frame of either format.
  std::size_t receive_batch(fc::protocol::CanAnyFrame* frames, std::uint64_t* timestamps_us, std::size_t max);
  std::size_t receive_batch_wait(fc::protocol::CanAnyFrame* frames, std::uint64_t* timestamps_us, std::size_t max,
                                 std::uint32_t timeout_us);
  /// poll() for readability; true when a frame is waiting. A pending socket error (POLLERR:
  /// the interface went down) is taken (take_socket_error), so a caller's loop does not spin.
  bool wait_readable(std::uint32_t timeout_us);
  /// Takes the socket's pending error (getsockopt SO_ERROR, which clears it): ENETDOWN is
  /// counted in network_down_reports, any other in rx_errors. For a caller that polls the
  /// descriptor itself: poll() reports POLLERR until the error is taken, by this or by the
  /// next send or receive. Returns true when there was one.
  bool take_socket_error();

  const SocketCanCounters& counters() const { return counters_; }
  /// Monotonic microseconds now (one counted system call).
  std::uint64_t now_us();

 private:
  /// What one recvmmsg brought: frames (perhaps none for the caller), nothing (EAGAIN: none
  /// queued, or the SO_RCVTIMEO wait expired), or an error.
  enum class ReadOutcome { kFrames, kNothing, kError };
  /// One recvmmsg; `elapsed_us` (optional) receives how long the kernel spent in it up to its
  /// last frame (measured through recvmmsg's timeout argument; only when frames came).
  std::size_t receive_into(fc::protocol::CanAnyFrame* frames, std::uint64_t* timestamps_us, std::size_t max, int flags,
                           ReadOutcome* outcome = nullptr, std::uint64_t* elapsed_us = nullptr);
  std::size_t receive_classic(fc::protocol::CanFrame* frames, std::uint64_t* timestamps_us, std::size_t max, int flags,
                              ReadOutcome* outcome = nullptr, std::uint64_t* elapsed_us = nullptr);
  /// Hands out frames left in try_receive's batch first (as the caller's frame type).
  template <typename Frame>
  std::size_t take_pending(Frame* frames, std::uint64_t* timestamps_us, std::size_t max);
  /// The wait loop of both receive_batch_wait: `receive(outcome, elapsed_us)` is one
  /// recvmmsg(MSG_WAITFORONE) returning the frames for the caller.
  template <typename Receive>
  std::size_t wait_for_frames(std::uint32_t timeout_us, Receive&& receive);
  std::size_t send_prepared(std::size_t count);
  void handle_error_frame(std::uint32_t can_id, const std::uint8_t* data);
  bool set_receive_timeout(std::uint32_t timeout_us);

  int fd_ = -1;
  const char* last_error_ = "";
  std::int64_t realtime_minus_monotonic_us_ = 0;
  int receive_buffer_bytes_ = 0;
  std::uint32_t receive_timeout_us_ = 0;  // 0: none set (blocking forever)
  std::uint32_t last_rxq_ovfl_ = 0;
  bool have_rxq_ovfl_ = false;
  bool fd_frames_ = false;

  CanBusState state_ = CanBusState::kActive;
  CanErrorCounters errors_{};
  SocketCanCounters counters_{};

  // try_receive's batch.
  std::array<fc::protocol::CanFrame, kMaxBatch> pending_{};
  std::array<std::uint64_t, kMaxBatch> pending_ts_{};
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;

  // Frames of either format read for a classic receive call (converted, FD ones dropped).
  std::array<fc::protocol::CanAnyFrame, kMaxBatch> any_scratch_{};

  // Scratch for sendmmsg / recvmmsg (opaque storage; the .cpp owns the Linux types).
  struct Scratch;
  alignas(16) std::array<std::byte, 28672> scratch_storage_{};
  Scratch& scratch();
};

static_assert(fc::hal::CanBus<SocketCanBus>);

}  // namespace fc::hal::linux_host
