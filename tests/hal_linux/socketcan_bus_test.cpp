// SocketCanBus (hal/linux/socketcan_bus.hpp) against a real CAN_RAW socket on vcan0.
//
// Run through sil/vcan/with_vcan (the ctest hal_socketcan does, via run_in_vcan.sh): the
// kernel of this machine has no AF_CAN. Without vcan0 every test skips, except under
// with_vcan (FC_VCAN_KERNEL set), where a missing vcan0 is a failure.
//
// Each test opens its own sockets, so frames of an earlier test never reach it (a CAN_RAW
// socket only queues frames that arrive after bind()). Frames sent on vcan0 are looped back
// by the CAN core to every other socket bound to it (not to the sender: no
// CAN_RAW_RECV_OWN_MSGS). Absence is shown with a marker: a frame sent after the one that
// must not arrive, from the same socket, so once the marker is in, the other frame would
// have been too.
#include "hal/linux/socketcan_bus.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "hal/interfaces/can_bus.hpp"
#include "hal/linux/monotonic_clock.hpp"

namespace fc::hal::linux_host {
namespace {

using fc::protocol::CanAnyFrame;
using fc::protocol::CanFrame;

constexpr const char* kInterface = "vcan0";
/// A classic-only vcan (MTU 16) that run_in_vcan.sh creates inside user-mode Linux.
constexpr const char* kClassicOnlyInterface = "fcvcan16";
/// A vcan of its own for the down/up test (run_in_vcan.sh creates it inside user-mode Linux).
constexpr const char* kDownUpInterface = "fcvcandown";
/// How long a test waits for frames that must arrive (generous: the machine is shared).
constexpr std::uint64_t kArrivalDeadlineUs = 5'000'000;
constexpr std::uint32_t kPollUs = 100'000;

std::uint64_t now_us() { return LinuxMonotonicClock{}.now_us(); }

/// The MTU of `name`, or -1 (errno in `err`).
int interface_mtu(const char* name, int& err) {
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    err = errno;
    return -1;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name, IFNAMSIZ - 1);
  const int r = ::ioctl(s, SIOCGIFMTU, &ifr);
  err = r == 0 ? 0 : errno;
  ::close(s);
  return r == 0 ? ifr.ifr_mtu : -1;
}

/// A raw CAN_RAW socket of the test's own, for frames the HAL cannot send (error frames).
class RawSocket {
 public:
  RawSocket() = default;
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  /// Opens and binds; err_mask != 0 sets CAN_RAW_ERR_FILTER, fd CAN_RAW_FD_FRAMES. Returns 0
  /// or the errno.
  int open(const char* name, can_err_mask_t err_mask, bool fd = false) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) return errno;
    if (err_mask != 0U && ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
      return errno;
    }
    const int on = 1;
    if (fd && ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) return errno;
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(::if_nametoindex(name));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) return errno;
    return 0;
  }
  /// 0 when the whole frame was written, else the errno (EIO for a short write).
  int write(const can_frame& f) {
    const ssize_t n = ::write(fd_, &f, sizeof(f));
    if (n < 0) return errno;
    return n == static_cast<ssize_t>(sizeof(f)) ? 0 : EIO;
  }
  /// The same for a CAN FD frame (CANFD_MTU bytes; the socket opened with fd).
  int write(const canfd_frame& f) {
    const ssize_t n = ::write(fd_, &f, sizeof(f));
    if (n < 0) return errno;
    return n == static_cast<ssize_t>(sizeof(f)) ? 0 : EIO;
  }
  /// Waits up to timeout_ms for a frame; true with the frame read.
  bool read(can_frame& f, int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    return ::read(fd_, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
  }
  /// Waits up to timeout_ms for a frame of either format; its size (CAN_MTU or CANFD_MTU)
  /// or -1.
  ssize_t read(canfd_frame& f, int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return -1;
    return ::read(fd_, &f, sizeof(f));
  }

 private:
  int fd_ = -1;
};

can_frame error_frame(canid_t classes, std::uint8_t controller, std::uint8_t tec, std::uint8_t rec) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = controller;
  f.data[6] = tec;
  f.data[7] = rec;
  return f;
}

can_frame raw_data_frame(std::uint32_t id29, std::uint8_t first_byte) {
  can_frame f{};
  f.can_id = (id29 & CAN_EFF_MASK) | CAN_EFF_FLAG;
  f.len = 1;
  f.data[0] = first_byte;
  return f;
}

CanFrame classic(std::uint32_t id, bool extended, std::uint8_t dlc, std::uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.dlc = dlc;
  for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = static_cast<std::uint8_t>(seed + 17U * i);
  return f;
}

CanAnyFrame fd_frame(std::uint32_t id, std::uint8_t length, bool brs, std::uint8_t seed) {
  CanAnyFrame f;
  f.id = id;
  f.extended = true;
  f.fd = true;
  f.bit_rate_switch = brs;
  f.length = length;
  for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = static_cast<std::uint8_t>(seed + 7U * i);
  return f;
}

CanAnyFrame classic_any(std::uint32_t id, std::uint8_t length, std::uint8_t seed) {
  return fc::protocol::to_any(classic(id, true, length, seed));
}

/// Frames received until `want` have arrived or the deadline passed (then fewer), through
/// the classic or the CanAnyFrame receive_batch_wait (chosen by Frame).
template <typename Frame>
std::vector<Frame> receive_n(SocketCanBus& bus, std::size_t want, std::vector<std::uint64_t>* timestamps = nullptr) {
  std::vector<Frame> got;
  std::vector<Frame> batch(SocketCanBus::kMaxBatch);
  std::vector<std::uint64_t> ts(SocketCanBus::kMaxBatch);
  const std::uint64_t deadline = now_us() + kArrivalDeadlineUs;
  while (got.size() < want && now_us() < deadline) {
    const std::size_t room = std::min(want - got.size(), batch.size());
    const std::size_t n = bus.receive_batch_wait(batch.data(), ts.data(), room, kPollUs);
    for (std::size_t i = 0; i < n; ++i) {
      got.push_back(batch[i]);
      if (timestamps != nullptr) timestamps->push_back(ts[i]);
    }
  }
  return got;
}

/// Waits until a frame is readable, then a little longer so a batch sent in one
/// sendmmsg is queued completely (the loopback delivers each frame before sendmmsg
/// returns; the pause is margin).
void wait_queued(SocketCanBus& bus) {
  ASSERT_TRUE(bus.wait_readable(static_cast<std::uint32_t>(kArrivalDeadlineUs)));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

void expect_same(const CanFrame& got, const CanFrame& want, std::size_t index) {
  SCOPED_TRACE("frame " + std::to_string(index));
  EXPECT_EQ(got.id, want.id);
  EXPECT_EQ(got.extended, want.extended);
  ASSERT_EQ(got.dlc, want.dlc);
  for (std::size_t i = 0; i < want.dlc; ++i) EXPECT_EQ(got.data[i], want.data[i]) << "byte " << i;
}

void expect_same(const CanAnyFrame& got, const CanAnyFrame& want) {
  EXPECT_EQ(got.id, want.id);
  EXPECT_EQ(got.extended, want.extended);
  EXPECT_EQ(got.fd, want.fd);
  EXPECT_EQ(got.bit_rate_switch, want.bit_rate_switch);
  EXPECT_EQ(got.error_state_indicator, want.error_state_indicator);
  ASSERT_EQ(got.length, want.length);
  for (std::size_t i = 0; i < want.length; ++i) EXPECT_EQ(got.data[i], want.data[i]) << "byte " << i;
}

class SocketCanBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::if_nametoindex(kInterface) == 0) {
      if (std::getenv("FC_VCAN_KERNEL") != nullptr) {
        FAIL() << "running under with_vcan (FC_VCAN_KERNEL set) but there is no " << kInterface;
      }
      GTEST_SKIP() << "no " << kInterface << " here: run through sil/vcan/with_vcan";
    }
  }

  static SocketCanOptions options(bool fd = false) {
    SocketCanOptions o;
    o.interface_name = kInterface;
    o.fd_frames = fd;
    return o;
  }

  /// A bus opened with `o` (the test fails if it cannot open).
  static std::unique_ptr<SocketCanBus> open_bus(const SocketCanOptions& o) {
    auto bus = std::make_unique<SocketCanBus>();
    EXPECT_TRUE(bus->open(o)) << o.interface_name << ": " << bus->last_error();
    return bus;
  }

  /// For the FD tests: vcan0 must be CAN FD capable (vcan's default MTU is CANFD_MTU).
  static void require_fd_mtu() {
    int err = 0;
    const int mtu = interface_mtu(kInterface, err);
    ASSERT_EQ(mtu, static_cast<int>(CANFD_MTU)) << kInterface << " MTU (errno " << err << ")";
  }
};

// --- 1. Classic round trip ----------------------------------------------------------------

TEST_F(SocketCanBusTest, ClassicFramesRoundTripInOrderWithTimestamps) {
  auto tx = open_bus(options());
  auto rx = open_bus(options());
  ASSERT_TRUE(tx->is_open() && rx->is_open());

  // Every DLC 0..8 with 29-bit IDs (including both ends of the range), then with 11-bit IDs.
  std::vector<CanFrame> sent;
  const std::uint32_t ids29[] = {0x00000000U, 0x1FFFFFFFU, 0x0804060AU, 0x104FB014U, 0x00000001U,
                                 0x10000000U, 0x15555555U, 0x0AAAAAAAU, 0x1F01557FU};
  const std::uint32_t ids11[] = {0x000U, 0x7FFU, 0x123U, 0x406U, 0x001U, 0x400U, 0x555U, 0x2AAU, 0x7FEU};
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) sent.push_back(classic(ids29[dlc], true, dlc, dlc));
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    sent.push_back(classic(ids11[dlc], false, dlc, static_cast<std::uint8_t>(100U + dlc)));
  }

  const std::uint64_t before = now_us();
  ASSERT_EQ(tx->send_batch(sent.data(), sent.size()), sent.size());
  EXPECT_EQ(tx->counters().frames_tx, sent.size());
  // And one through the CanBus concept's try_send.
  const CanFrame single = classic(0x1ABCDEF0U, true, 2, 42);
  ASSERT_TRUE(tx->try_send(single));
  EXPECT_EQ(tx->counters().frames_tx, sent.size() + 1);
  sent.push_back(single);

  std::vector<std::uint64_t> ts;
  const std::vector<CanFrame> got = receive_n<CanFrame>(*rx, sent.size(), &ts);
  const std::uint64_t after = now_us();
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) expect_same(got[i], sent[i], i);
  EXPECT_EQ(rx->counters().frames_rx, sent.size());
  EXPECT_EQ(rx->counters().frames_tx, 0U);
  // The sender does not hear its own frames (no CAN_RAW_RECV_OWN_MSGS).
  CanFrame own;
  std::uint64_t own_ts = 0;
  EXPECT_FALSE(tx->try_receive(own, own_ts));
  EXPECT_EQ(tx->counters().frames_rx, 0U);

  // Kernel receive stamps, on the CLOCK_MONOTONIC time line (1 s: cannot flake).
  constexpr std::uint64_t kSlackUs = 1'000'000;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_GE(ts[i] + kSlackUs, before);
    EXPECT_LE(ts[i], after + kSlackUs);
    if (i > 0) {
      EXPECT_GE(ts[i], ts[i - 1]);
    }
  }
}

TEST_F(SocketCanBusTest, TryReceivePopsOneBatchFilledByOneSystemCall) {
  auto tx = open_bus(options());
  auto rx = open_bus(options());
  ASSERT_TRUE(tx->is_open() && rx->is_open());
  CanFrame f;
  std::uint64_t ts = 0;
  EXPECT_FALSE(rx->try_receive(f, ts));

  const CanFrame frames[] = {classic(0x100U, true, 1, 1), classic(0x200U, true, 2, 2), classic(0x300U, true, 3, 3)};
  ASSERT_EQ(tx->send_batch(frames, 3), 3U);
  wait_queued(*rx);
  const std::uint64_t syscalls = rx->counters().syscalls;
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(rx->try_receive(f, ts)) << i;
    expect_same(f, frames[i], i);
  }
  EXPECT_EQ(rx->counters().syscalls, syscalls + 1) << "three try_receive calls, one recvmmsg";
  EXPECT_FALSE(rx->try_receive(f, ts));
}

// --- 2. One batch, one system call --------------------------------------------------------

TEST_F(SocketCanBusTest, BatchOfTenIsOneSendmmsgAndOneRecvmmsg) {
  auto tx = open_bus(options());
  auto rx = open_bus(options());
  ASSERT_TRUE(tx->is_open() && rx->is_open());
  std::vector<CanFrame> frames;
  for (std::uint8_t i = 0; i < 10; ++i) {
    frames.push_back(classic(fc::protocol::make_message_id(8, 1030, i), true, 8, i));
  }

  const std::uint64_t tx_before = tx->counters().syscalls;
  ASSERT_EQ(tx->send_batch(frames.data(), frames.size()), frames.size());
  EXPECT_EQ(tx->counters().syscalls, tx_before + 1);
  EXPECT_EQ(tx->counters().frames_tx, 10U);

  wait_queued(*rx);
  std::vector<CanFrame> got(SocketCanBus::kMaxBatch);
  std::vector<std::uint64_t> ts(SocketCanBus::kMaxBatch);
  const std::uint64_t rx_before = rx->counters().syscalls;
  ASSERT_EQ(rx->receive_batch(got.data(), ts.data(), got.size()), frames.size());
  // One recvmmsg, and no clock read: every frame carried its SO_TIMESTAMP.
  EXPECT_EQ(rx->counters().syscalls, rx_before + 1);
  EXPECT_EQ(rx->counters().frames_rx, 10U);
  for (std::size_t i = 0; i < frames.size(); ++i) expect_same(got[i], frames[i], i);
}

// --- 3. Kernel acceptance filter ----------------------------------------------------------

TEST_F(SocketCanBusTest, KernelFilterPassesOnlyTheMatchingFrames) {
  using namespace fc::protocol;
  SocketCanOptions filtered = options();
  filtered.filters = &kPlantRxFilter;
  filtered.filter_count = 1;
  auto rx = open_bus(filtered);
  auto witness = open_bus(options());  // unfiltered: hears everything
  auto tx = open_bus(options());
  ASSERT_TRUE(rx->is_open() && witness->is_open() && tx->is_open());

  const CanFrame frames[] = {
      // RawCommand from another node: no.
      classic(make_message_id(kRawCommandPriority, kRawCommandDataTypeId, 11), true, 8, 1),
      // RawCommand from the flight controller: yes.
      classic(make_message_id(kRawCommandPriority, kRawCommandDataTypeId, kFlightControllerNodeId), true, 8, 2),
      // The vehicle state from the plant: no.
      classic(make_message_id(kVehicleStatePriority, kVehicleStateDataTypeId, kPlantNodeId), true, 8, 3),
      // RawCommand from the flight controller at another priority (priority is not filtered): yes.
      classic(make_message_id(0, kRawCommandDataTypeId, kFlightControllerNodeId), true, 4, 4),
      // An 11-bit frame whose bits look like the matching ID: no (the filter requires EFF).
      classic(make_message_id(kRawCommandPriority, kRawCommandDataTypeId, kFlightControllerNodeId) & 0x7FFU, false, 8,
              5),
      // The last one does not match, so once the witness has it, rx has had every chance.
      classic(make_message_id(kRawCommandPriority, kVehicleStateDataTypeId, kFlightControllerNodeId), true, 8, 6),
  };
  constexpr std::size_t kCount = sizeof(frames) / sizeof(frames[0]);
  ASSERT_EQ(tx->send_batch(frames, kCount), kCount);

  EXPECT_EQ(receive_n<CanFrame>(*witness, kCount).size(), kCount);
  const std::vector<CanFrame> got = receive_n<CanFrame>(*rx, 2);
  ASSERT_EQ(got.size(), 2U);
  expect_same(got[0], frames[1], 1);
  expect_same(got[1], frames[3], 3);
  EXPECT_TRUE(kPlantRxFilter.matches(got[0].id));
  CanFrame extra[4];
  std::uint64_t ts[4];
  EXPECT_EQ(rx->receive_batch_wait(extra, ts, 4, 100'000), 0U) << "a non-matching frame came through";
  EXPECT_EQ(rx->counters().frames_rx, 2U);
}

// --- 4. CAN FD ----------------------------------------------------------------------------

TEST_F(SocketCanBusTest, FdFrameRoundTripsWithAllBytesAndFlags) {
  require_fd_mtu();
  auto tx = open_bus(options(true));
  auto rx = open_bus(options(true));
  ASSERT_TRUE(tx->is_open() && rx->is_open());

  const CanAnyFrame frames[] = {
      fd_frame(0x104FB114U, 64, true, 9),                                    // 64 bytes, bit-rate switch
      fd_frame(0x00000123U, 12, false, 1),                                   // the smallest length above 8, no BRS
      fd_frame(0x1FFFFFFFU, 48, true, 200), classic_any(0x0804060AU, 8, 5),  // a classic frame on the same FD socket
  };
  ASSERT_EQ(tx->send_batch(frames, 4), 4U);
  EXPECT_EQ(tx->counters().frames_tx, 4U);
  EXPECT_EQ(tx->counters().tx_invalid, 0U);

  const std::vector<CanAnyFrame> got = receive_n<CanAnyFrame>(*rx, 4);
  ASSERT_EQ(got.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    expect_same(got[i], frames[i]);
  }
  EXPECT_TRUE(got[0].fd);
  EXPECT_TRUE(got[0].bit_rate_switch);
  EXPECT_EQ(got[0].length, 64);
  EXPECT_FALSE(got[3].fd) << "a classic frame read by an FD socket is still classic";
  EXPECT_EQ(rx->counters().frames_rx, 4U);
  EXPECT_EQ(rx->counters().rx_fd_dropped, 0U);
}

TEST_F(SocketCanBusTest, FdFrameReachingTheClassicReceiveCallIsCountedAndDropped) {
  require_fd_mtu();
  auto tx = open_bus(options(true));
  auto rx = open_bus(options(true));
  ASSERT_TRUE(tx->is_open() && rx->is_open());

  const CanAnyFrame frames[] = {fd_frame(0x104FB114U, 64, true, 3), classic_any(0x0804060AU, 3, 7)};
  ASSERT_EQ(tx->send_batch(frames, 2), 2U);
  const std::vector<CanFrame> got = receive_n<CanFrame>(*rx, 1);
  ASSERT_EQ(got.size(), 1U);
  CanFrame marker;
  ASSERT_TRUE(fc::protocol::to_classic(frames[1], marker));
  expect_same(got[0], marker, 0);
  EXPECT_EQ(rx->counters().rx_fd_dropped, 1U);
  EXPECT_EQ(rx->counters().frames_rx, 1U) << "the dropped FD frame is not counted as handed out";
}

TEST_F(SocketCanBusTest, ClassicSocketNeverSeesFdFrames) {
  require_fd_mtu();
  auto tx = open_bus(options(true));
  auto rx = open_bus(options(false));
  ASSERT_TRUE(tx->is_open() && rx->is_open());

  const CanAnyFrame frames[] = {fd_frame(0x104FB114U, 64, true, 3), classic_any(0x0804060AU, 6, 7),
                                fd_frame(0x104FB115U, 8, false, 4), classic_any(0x0804060BU, 0, 0)};
  ASSERT_EQ(tx->send_batch(frames, 4), 4U);
  // Through the CanAnyFrame API, which would pass FD frames on: the kernel did not deliver them.
  const std::vector<CanAnyFrame> got = receive_n<CanAnyFrame>(*rx, 2);
  ASSERT_EQ(got.size(), 2U);
  expect_same(got[0], frames[1]);
  expect_same(got[1], frames[3]);
  CanAnyFrame extra[4];
  std::uint64_t ts[4];
  EXPECT_EQ(rx->receive_batch_wait(extra, ts, 4, 100'000), 0U);
  EXPECT_EQ(rx->counters().rx_fd_dropped, 0U) << "dropped by the kernel, never read";
  EXPECT_EQ(rx->counters().rx_unexpected_size, 0U);
  EXPECT_EQ(rx->counters().frames_rx, 2U);
}

TEST_F(SocketCanBusTest, InvalidFdSendsAreRefusedWithoutASystemCall) {
  require_fd_mtu();
  auto classic_bus = open_bus(options(false));
  auto fd_bus = open_bus(options(true));
  ASSERT_TRUE(classic_bus->is_open() && fd_bus->is_open());

  // An FD frame on a bus opened without fd_frames.
  const CanAnyFrame fd64 = fd_frame(0x104FB114U, 64, true, 1);
  std::uint64_t syscalls = classic_bus->counters().syscalls;
  EXPECT_EQ(classic_bus->send_batch(&fd64, 1), 0U);
  EXPECT_EQ(classic_bus->counters().syscalls, syscalls);
  EXPECT_EQ(classic_bus->counters().tx_invalid, 1U);
  EXPECT_EQ(classic_bus->counters().frames_tx, 0U);
  EXPECT_EQ(classic_bus->error_counters().transmit_rejections, 1U);

  // An FD frame of a length CAN FD does not have (13), on an FD bus.
  const CanAnyFrame fd13 = fd_frame(0x104FB114U, 13, false, 1);
  syscalls = fd_bus->counters().syscalls;
  EXPECT_EQ(fd_bus->send_batch(&fd13, 1), 0U);
  EXPECT_EQ(fd_bus->counters().syscalls, syscalls);
  EXPECT_EQ(fd_bus->counters().tx_invalid, 1U);
  EXPECT_EQ(fd_bus->counters().frames_tx, 0U);
  EXPECT_EQ(fd_bus->error_counters().transmit_rejections, 1U);
  EXPECT_EQ(fd_bus->state(), CanBusState::kActive);
}

TEST_F(SocketCanBusTest, ClassicAnyFrameLongerThanEightBytesIsRefusedNotTruncated) {
  require_fd_mtu();
  auto classic_bus = open_bus(options(false));
  auto fd_bus = open_bus(options(true));
  auto rx = open_bus(options(true));
  ASSERT_TRUE(classic_bus->is_open() && fd_bus->is_open() && rx->is_open());

  // fd == false with 9 and with 12 bytes: no classic frame has them, so no system call (the
  // frame used to go out cut to 8 bytes), on either kind of bus.
  CanAnyFrame long_classic = classic_any(0x0804060AU, 8, 1);
  for (SocketCanBus* bus : {classic_bus.get(), fd_bus.get()}) {
    for (const std::uint8_t length : {std::uint8_t{9}, std::uint8_t{12}}) {
      SCOPED_TRACE(std::string(bus == fd_bus.get() ? "FD bus, " : "classic bus, ") + std::to_string(length) + " bytes");
      long_classic.length = length;
      const std::uint64_t syscalls = bus->counters().syscalls;
      const std::uint64_t invalid = bus->counters().tx_invalid;
      const std::uint32_t rejections = bus->error_counters().transmit_rejections;
      EXPECT_EQ(bus->send_batch(&long_classic, 1), 0U);
      EXPECT_EQ(bus->counters().syscalls, syscalls) << "refused before the kernel";
      EXPECT_EQ(bus->counters().tx_invalid, invalid + 1);
      EXPECT_EQ(bus->error_counters().transmit_rejections, rejections + 1U);
      EXPECT_EQ(bus->counters().frames_tx, 0U);
    }
  }
  // Nothing reached the bus: the marker, sent after them from the same bus, comes alone.
  const CanAnyFrame marker = classic_any(0x0804060BU, 8, 2);
  ASSERT_EQ(fd_bus->send_batch(&marker, 1), 1U);
  const std::vector<CanAnyFrame> got = receive_n<CanAnyFrame>(*rx, 1);
  ASSERT_EQ(got.size(), 1U);
  expect_same(got[0], marker);
  CanAnyFrame extra[4];
  std::uint64_t ts[4];
  EXPECT_EQ(rx->receive_batch(extra, ts, 4), 0U);
  EXPECT_EQ(rx->counters().frames_rx, 1U);
}

TEST_F(SocketCanBusTest, AnyBatchCountsOnlyTheInvalidFrameAndSendsTheOnesBeforeIt) {
  require_fd_mtu();
  auto tx = open_bus(options(true));
  auto rx = open_bus(options(true));
  ASSERT_TRUE(tx->is_open() && rx->is_open());

  // Valid, invalid (FD length 13), valid: the first goes out (one sendmmsg), the second is
  // the one invalid frame, the third is not attempted (not sent, but not invalid either).
  const CanAnyFrame batch[] = {classic_any(0x0804060AU, 4, 1), fd_frame(0x104FB114U, 13, true, 2),
                               fd_frame(0x104FB115U, 12, true, 3)};
  const std::uint64_t syscalls = tx->counters().syscalls;
  EXPECT_EQ(tx->send_batch(batch, 3), 1U);
  EXPECT_EQ(tx->counters().syscalls, syscalls + 1);
  EXPECT_EQ(tx->counters().frames_tx, 1U);
  EXPECT_EQ(tx->counters().tx_invalid, 1U) << "only the invalid frame";
  EXPECT_EQ(tx->error_counters().transmit_rejections, 2U) << "the invalid frame and the one not attempted";

  // The invalid frame first: nothing is sent, still one invalid frame.
  const CanAnyFrame first_bad[] = {fd_frame(0x104FB114U, 63, false, 4), classic_any(0x0804060CU, 1, 5),
                                   classic_any(0x0804060DU, 2, 6)};
  EXPECT_EQ(tx->send_batch(first_bad, 3), 0U);
  EXPECT_EQ(tx->counters().syscalls, syscalls + 1);
  EXPECT_EQ(tx->counters().tx_invalid, 2U);
  EXPECT_EQ(tx->error_counters().transmit_rejections, 5U);

  // A classic frame of 9 bytes in the middle counts the same way.
  CanAnyFrame long_classic = classic_any(0x0804060EU, 8, 7);
  long_classic.length = 9;
  const CanAnyFrame middle_bad[] = {fd_frame(0x104FB116U, 64, true, 8), long_classic, classic_any(0x0804060FU, 3, 9)};
  EXPECT_EQ(tx->send_batch(middle_bad, 3), 1U);
  EXPECT_EQ(tx->counters().frames_tx, 2U);
  EXPECT_EQ(tx->counters().tx_invalid, 3U);
  EXPECT_EQ(tx->error_counters().transmit_rejections, 7U);

  // What went out: exactly the two frames before the invalid ones.
  const std::vector<CanAnyFrame> got = receive_n<CanAnyFrame>(*rx, 2);
  ASSERT_EQ(got.size(), 2U);
  expect_same(got[0], batch[0]);
  expect_same(got[1], middle_bad[0]);
  const CanAnyFrame marker = classic_any(0x08040610U, 1, 10);
  ASSERT_EQ(tx->send_batch(&marker, 1), 1U);
  const std::vector<CanAnyFrame> rest = receive_n<CanAnyFrame>(*rx, 1);
  ASSERT_EQ(rest.size(), 1U);
  expect_same(rest[0], marker);
}

TEST_F(SocketCanBusTest, FdErrorStateIndicatorGoesOutAndComesInAsCanfdEsi) {
  require_fd_mtu();
  auto tx = open_bus(options(true));
  auto rx = open_bus(options(true));
  RawSocket raw;
  const int err = raw.open(kInterface, 0, true);
  ASSERT_EQ(err, 0) << "raw CAN FD socket: " << std::strerror(err);
  ASSERT_TRUE(tx->is_open() && rx->is_open());

  // Every BRS/ESI combination, and a classic frame asking for ESI (classic frames have no
  // such bit: it goes out and comes back without).
  std::vector<CanAnyFrame> sent;
  for (int i = 0; i < 4; ++i) {
    CanAnyFrame f = fd_frame(0x104FB114U + static_cast<std::uint32_t>(i), 12, (i & 1) != 0, static_cast<std::uint8_t>(i));
    f.error_state_indicator = (i & 2) != 0;
    sent.push_back(f);
  }
  CanAnyFrame classic_esi = classic_any(0x0804060AU, 8, 9);
  classic_esi.error_state_indicator = true;
  sent.push_back(classic_esi);
  ASSERT_EQ(tx->send_batch(sent.data(), sent.size()), sent.size());

  // On the wire (a raw socket of the test's own): canfd_frame.flags.
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    canfd_frame f{};
    ASSERT_EQ(raw.read(f, 5000), static_cast<ssize_t>(CANFD_MTU));
    EXPECT_EQ(f.can_id, (sent[i].id | CAN_EFF_FLAG));
    EXPECT_EQ((f.flags & CANFD_BRS) != 0, sent[i].bit_rate_switch);
    EXPECT_EQ((f.flags & CANFD_ESI) != 0, sent[i].error_state_indicator);
    EXPECT_NE(f.flags & CANFD_FDF, 0) << "an FD frame is marked CANFD_FDF";
  }
  canfd_frame c{};
  ASSERT_EQ(raw.read(c, 5000), static_cast<ssize_t>(CAN_MTU));

  // Through the HAL's receive side.
  const std::vector<CanAnyFrame> got = receive_n<CanAnyFrame>(*rx, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    expect_same(got[i], sent[i]);
  }
  CanAnyFrame classic_back = classic_esi;
  classic_back.error_state_indicator = false;
  expect_same(got[4], classic_back);

  // And in from another transmitter: ESI without BRS, then BRS without ESI.
  canfd_frame in{};
  in.can_id = 0x104FB120U | CAN_EFF_FLAG;
  in.len = 16;
  in.flags = CANFD_ESI;
  for (std::uint8_t i = 0; i < in.len; ++i) in.data[i] = static_cast<std::uint8_t>(0xA0U + i);
  ASSERT_EQ(raw.write(in), 0);
  in.can_id = 0x104FB121U | CAN_EFF_FLAG;
  in.flags = CANFD_BRS;
  ASSERT_EQ(raw.write(in), 0);
  const std::vector<CanAnyFrame> from_raw = receive_n<CanAnyFrame>(*rx, 2);
  ASSERT_EQ(from_raw.size(), 2U);
  EXPECT_TRUE(from_raw[0].fd);
  EXPECT_TRUE(from_raw[0].error_state_indicator);
  EXPECT_FALSE(from_raw[0].bit_rate_switch);
  EXPECT_EQ(from_raw[0].length, 16);
  EXPECT_EQ(from_raw[0].data[15], 0xAF);
  EXPECT_FALSE(from_raw[1].error_state_indicator);
  EXPECT_TRUE(from_raw[1].bit_rate_switch);
}

// --- 5. Waiting without traffic -----------------------------------------------------------

TEST_F(SocketCanBusTest, WaitsWithoutTrafficTimeOut) {
  auto rx = open_bus(options());
  ASSERT_TRUE(rx->is_open());
  constexpr std::uint32_t kTimeoutUs = 200'000;
  // SO_RCVTIMEO counts in jiffies and may end up to one tick early (CONFIG_HZ 100 at most
  // 10 ms): 20 ms tolerance. No upper bound: the machine is shared.
  constexpr std::uint64_t kToleranceUs = 20'000;
  CanFrame frames[8];
  std::uint64_t ts[8];

  std::uint64_t t0 = now_us();
  EXPECT_EQ(rx->receive_batch_wait(frames, ts, 8, kTimeoutUs), 0U);
  EXPECT_GE(now_us() - t0, kTimeoutUs - kToleranceUs);
  EXPECT_EQ(rx->counters().wait_timeouts, 1U);

  // The same timeout again: SO_RCVTIMEO stays set, so the wait is one system call.
  const std::uint64_t syscalls = rx->counters().syscalls;
  CanAnyFrame any[8];
  t0 = now_us();
  EXPECT_EQ(rx->receive_batch_wait(any, ts, 8, kTimeoutUs), 0U);
  EXPECT_GE(now_us() - t0, kTimeoutUs - kToleranceUs);
  EXPECT_EQ(rx->counters().wait_timeouts, 2U);
  EXPECT_EQ(rx->counters().syscalls, syscalls + 1);

  // poll() rounds up to milliseconds and never ends early.
  t0 = now_us();
  EXPECT_FALSE(rx->wait_readable(kTimeoutUs));
  EXPECT_GE(now_us() - t0, kTimeoutUs - kToleranceUs);
  EXPECT_EQ(rx->counters().wait_timeouts, 3U);
  EXPECT_EQ(rx->counters().frames_rx, 0U);
  EXPECT_EQ(rx->counters().rx_errors, 0U);
}

TEST_F(SocketCanBusTest, ClassicWaitWaitsOnThroughFdFramesUntilTheTimeoutOrAClassicFrame) {
  require_fd_mtu();
  auto tx = open_bus(options(true));
  auto rx = open_bus(options(true));
  ASSERT_TRUE(tx->is_open() && rx->is_open());
  constexpr std::uint32_t kTimeoutUs = 300'000;
  constexpr std::uint64_t kToleranceUs = 20'000;  // SO_RCVTIMEO may end a jiffy early
  CanFrame frames[8];
  std::uint64_t ts[8];

  // Only FD frames queued: the classic wait drops them and waits out the whole timeout.
  const CanAnyFrame fd_only[] = {fd_frame(0x104FB114U, 64, true, 1), fd_frame(0x104FB115U, 12, false, 2)};
  ASSERT_EQ(tx->send_batch(fd_only, 2), 2U);
  wait_queued(*rx);
  const std::uint64_t syscalls = rx->counters().syscalls;
  std::uint64_t t0 = now_us();
  EXPECT_EQ(rx->receive_batch_wait(frames, ts, 8, kTimeoutUs), 0U);
  EXPECT_GE(now_us() - t0, kTimeoutUs - kToleranceUs) << "returned before the timeout";
  EXPECT_EQ(rx->counters().rx_fd_dropped, 2U);
  EXPECT_EQ(rx->counters().wait_timeouts, 1U) << "a real timeout";
  EXPECT_EQ(rx->counters().frames_rx, 0U);
  // setsockopt(SO_RCVTIMEO), recvmmsg (the FD frames), a clock read, setsockopt (the time
  // left), recvmmsg (times out).
  EXPECT_EQ(rx->counters().syscalls, syscalls + 5);

  // FD frames first, a classic frame 100 ms later: the wait returns the classic frame.
  const CanFrame late = classic(0x0804060AU, true, 5, 3);
  ASSERT_EQ(tx->send_batch(fd_only, 2), 2U);
  wait_queued(*rx);
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(tx->try_send(late));
  });
  t0 = now_us();
  const std::size_t n = rx->receive_batch_wait(frames, ts, 8, static_cast<std::uint32_t>(kArrivalDeadlineUs));
  const std::uint64_t waited = now_us() - t0;
  sender.join();
  ASSERT_EQ(n, 1U) << "after " << waited << " us";
  expect_same(frames[0], late, 0);
  EXPECT_EQ(rx->counters().rx_fd_dropped, 4U);
  EXPECT_EQ(rx->counters().wait_timeouts, 1U) << "no timeout counted";
  EXPECT_EQ(rx->counters().frames_rx, 1U);
}

// --- 6. Error frames -> bus state ---------------------------------------------------------

TEST_F(SocketCanBusTest, WaitsWaitOnThroughErrorFramesUntilTheTimeout) {
  RawSocket injector;
  RawSocket probe;
  int err = injector.open(kInterface, 0);
  ASSERT_EQ(err, 0) << "raw socket: " << std::strerror(err);
  err = probe.open(kInterface, CAN_ERR_MASK);
  ASSERT_EQ(err, 0) << "raw socket with CAN_RAW_ERR_FILTER: " << std::strerror(err);
  auto rx = open_bus(options());
  ASSERT_TRUE(rx->is_open());
  constexpr std::uint32_t kTimeoutUs = 300'000;
  constexpr std::uint64_t kToleranceUs = 20'000;

  const can_frame passive = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_RX_PASSIVE, 130, 7);
  err = injector.write(passive);
  if (err != 0) GTEST_SKIP() << "the kernel refused to send an error frame: " << std::strerror(err);
  can_frame seen{};
  if (!probe.read(seen, 2000)) GTEST_SKIP() << "the kernel did not deliver the error frame within 2 s";

  // The classic call: only the error frame is queued.
  CanFrame frames[8];
  std::uint64_t ts[8];
  std::uint64_t t0 = now_us();
  EXPECT_EQ(rx->receive_batch_wait(frames, ts, 8, kTimeoutUs), 0U);
  EXPECT_GE(now_us() - t0, kTimeoutUs - kToleranceUs) << "returned before the timeout";
  EXPECT_EQ(rx->counters().error_frames, 1U);
  EXPECT_EQ(rx->state(), CanBusState::kPassive);
  EXPECT_EQ(rx->counters().wait_timeouts, 1U);

  // The CanAnyFrame call, the same.
  ASSERT_EQ(injector.write(error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_RX_WARNING, 100, 96)), 0);
  ASSERT_TRUE(probe.read(seen, 2000));
  CanAnyFrame any[8];
  t0 = now_us();
  EXPECT_EQ(rx->receive_batch_wait(any, ts, 8, kTimeoutUs), 0U);
  EXPECT_GE(now_us() - t0, kTimeoutUs - kToleranceUs) << "returned before the timeout";
  EXPECT_EQ(rx->counters().error_frames, 2U);
  EXPECT_EQ(rx->state(), CanBusState::kWarning);
  EXPECT_EQ(rx->counters().wait_timeouts, 2U);

  // An error frame, then a data frame 100 ms later: the data frame, no timeout.
  ASSERT_EQ(injector.write(error_frame(CAN_ERR_RESTARTED, 0, 0, 0)), 0);
  ASSERT_TRUE(probe.read(seen, 2000));
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(injector.write(raw_data_frame(0x0804060AU, 0x5A)), 0);
  });
  const std::size_t n = rx->receive_batch_wait(any, ts, 8, static_cast<std::uint32_t>(kArrivalDeadlineUs));
  sender.join();
  ASSERT_EQ(n, 1U);
  EXPECT_EQ(any[0].id, 0x0804060AU);
  EXPECT_EQ(any[0].data[0], 0x5A);
  EXPECT_EQ(rx->counters().error_frames, 3U);
  EXPECT_EQ(rx->state(), CanBusState::kActive);
  EXPECT_EQ(rx->counters().wait_timeouts, 2U);
}

TEST_F(SocketCanBusTest, ErrorFramesSetTheBusStateAndCounters) {
  // First: does vcan loop an error frame written by a raw socket back to a socket with
  // CAN_RAW_ERR_FILTER? (It does on Linux 6.1: the CAN core does not check CAN_ERR_FLAG
  // on send, and can_rcv_filter hands the frame to the error-frame receivers.)
  RawSocket injector;
  RawSocket probe;
  int err = injector.open(kInterface, 0);
  ASSERT_EQ(err, 0) << "raw socket: " << std::strerror(err);
  err = probe.open(kInterface, CAN_ERR_MASK);
  ASSERT_EQ(err, 0) << "raw socket with CAN_RAW_ERR_FILTER: " << std::strerror(err);
  SocketCanOptions no_errors = options();
  no_errors.error_frames = false;
  auto deaf = open_bus(no_errors);  // opened before the first error frame, too
  auto rx = open_bus(options());
  ASSERT_TRUE(rx->is_open() && deaf->is_open());
  ASSERT_EQ(rx->state(), CanBusState::kActive);

  const can_frame passive = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_RX_PASSIVE, 130, 7);
  err = injector.write(passive);
  if (err != 0) {
    GTEST_SKIP() << "the kernel refused to send an error frame from a CAN_RAW socket: write() errno " << err << " ("
                 << std::strerror(err) << ")";
  }
  can_frame seen{};
  if (!probe.read(seen, 2000)) {
    GTEST_SKIP() << "the kernel accepted the error frame but did not deliver it to a CAN_RAW_ERR_FILTER socket "
                    "within 2 s";
  }
  ASSERT_EQ(seen.can_id, passive.can_id);

  // Each error frame is followed by a data frame from the same socket: once that marker is
  // in, the error frame has been read (and must not have been handed out as data).
  std::uint8_t marker = 0;
  const std::uint32_t marker_id = 0x0804060AU;
  const auto expect_only_marker = [&](const char* what) {
    SCOPED_TRACE(what);
    ASSERT_EQ(injector.write(raw_data_frame(marker_id, marker)), 0);
    const std::vector<CanFrame> got = receive_n<CanFrame>(*rx, 1);
    ASSERT_EQ(got.size(), 1U);
    EXPECT_EQ(got[0].id, marker_id);
    EXPECT_EQ(got[0].dlc, 1);
    EXPECT_EQ(got[0].data[0], marker) << "an error frame was handed out as data";
    ++marker;
  };

  expect_only_marker("error passive");
  EXPECT_EQ(rx->state(), CanBusState::kPassive);
  EXPECT_EQ(rx->error_counters().transmit_errors, 130);
  EXPECT_EQ(rx->error_counters().receive_errors, 7);
  EXPECT_EQ(rx->counters().error_frames, 1U);
  EXPECT_EQ(rx->counters().frames_rx, 1U);

  ASSERT_EQ(injector.write(error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_RX_WARNING, 100, 96)), 0);
  expect_only_marker("error warning");
  EXPECT_EQ(rx->state(), CanBusState::kWarning);
  EXPECT_EQ(rx->error_counters().transmit_errors, 100);
  EXPECT_EQ(rx->error_counters().receive_errors, 96);
  EXPECT_EQ(rx->counters().error_frames, 2U);

  ASSERT_EQ(injector.write(error_frame(CAN_ERR_BUSOFF, 0, 0, 0)), 0);
  expect_only_marker("bus off");
  EXPECT_EQ(rx->state(), CanBusState::kBusOff);
  EXPECT_EQ(rx->error_counters().transmit_errors, 100) << "a frame without CAN_ERR_CNT keeps the counters";
  EXPECT_EQ(rx->counters().error_frames, 3U);

  ASSERT_EQ(injector.write(error_frame(CAN_ERR_RESTARTED, 0, 0, 0)), 0);
  expect_only_marker("restarted");
  EXPECT_EQ(rx->state(), CanBusState::kActive);
  EXPECT_EQ(rx->counters().error_frames, 4U);
  EXPECT_EQ(rx->counters().frames_rx, 4U);

  // A bus opened with error_frames = false: the kernel delivers none, the state stays.
  const std::vector<CanFrame> deaf_got = receive_n<CanFrame>(*deaf, 4);
  EXPECT_EQ(deaf_got.size(), 4U) << "the markers";
  EXPECT_EQ(deaf->counters().error_frames, 0U);
  EXPECT_EQ(deaf->state(), CanBusState::kActive);
}

// --- 7. open() -----------------------------------------------------------------------------

/// net.core.rmem_max, or -1.
long rmem_max() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  long v = -1;
  in >> v;
  return in ? v : -1;
}

/// receive_buffer_bytes() of a bus opened asking for `request` bytes by a process without
/// CAP_NET_ADMIN (so SO_RCVBUFFORCE fails and SO_RCVBUF is used): this process when it is
/// not root, else a child that became `nobody`. -1 when that could not be arranged.
int unprivileged_receive_buffer(const char* interface_name, int request) {
  const auto measure = [&] {
    SocketCanBus bus;
    SocketCanOptions o;
    o.interface_name = interface_name;
    o.receive_buffer_bytes = request;
    return bus.open(o) ? bus.receive_buffer_bytes() : -1;
  };
  if (::geteuid() != 0) return measure();
  int p[2];
  if (::pipe(p) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::close(p[0]);
    int v = -1;
    if (::setgid(65534) == 0 && ::setuid(65534) == 0) v = measure();
    const bool ok = ::write(p[1], &v, sizeof(v)) == static_cast<ssize_t>(sizeof(v));
    ::_exit(ok ? 0 : 1);
  }
  ::close(p[1]);
  int v = -1;
  if (::read(p[0], &v, sizeof(v)) != static_cast<ssize_t>(sizeof(v))) v = -1;
  ::close(p[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return v;
}

TEST_F(SocketCanBusTest, ReceiveBufferBytesIsWhatTheKernelSet) {
  // The kernel default.
  auto plain = open_bus(options());
  ASSERT_TRUE(plain->is_open());
  EXPECT_GT(plain->receive_buffer_bytes(), 0);

  // The kernel doubles what it is asked for (bookkeeping overhead); SO_RCVBUFFORCE (root)
  // takes any size.
  constexpr int kRequest = 3 << 20;
  SocketCanOptions o = options();
  o.receive_buffer_bytes = kRequest;
  auto asked = open_bus(o);
  ASSERT_TRUE(asked->is_open());
  if (::geteuid() == 0) {
    EXPECT_EQ(asked->receive_buffer_bytes(), 2 * kRequest);
  }

  // Without the privilege, SO_RCVBUF is clamped to rmem_max without an error: the size read
  // back shows it.
  const long max = rmem_max();
  if (max <= 0 || max > (1 << 28)) GTEST_SKIP() << "net.core.rmem_max unreadable or huge: " << max;
  const int request = static_cast<int>(4 * max);
  const int got = unprivileged_receive_buffer(kInterface, request);
  ASSERT_GT(got, 0) << "could not open a bus without CAP_NET_ADMIN";
  EXPECT_EQ(got, static_cast<int>(2 * max)) << "asked for " << request << ", rmem_max " << max;

  plain->close();
  EXPECT_EQ(plain->receive_buffer_bytes(), 0);
}

TEST_F(SocketCanBusTest, OpenFailsOnANonexistentInterface) {
  SocketCanBus bus;
  SocketCanOptions o = options();
  o.interface_name = "fcnosuchcan0";
  ASSERT_EQ(::if_nametoindex(o.interface_name), 0U);
  EXPECT_FALSE(bus.open(o));
  EXPECT_FALSE(bus.is_open());
  EXPECT_GT(std::strlen(bus.last_error()), 0U);
  o.fd_frames = true;
  EXPECT_FALSE(bus.open(o));
  EXPECT_GT(std::strlen(bus.last_error()), 0U);
}

TEST_F(SocketCanBusTest, OpenWithFdFramesFailsOnAClassicOnlyInterface) {
  if (::if_nametoindex(kClassicOnlyInterface) == 0) {
    GTEST_SKIP() << "no " << kClassicOnlyInterface
                 << " (a vcan with MTU 16): tests/hal_linux/run_in_vcan.sh creates it inside user-mode Linux";
  }
  int err = 0;
  ASSERT_EQ(interface_mtu(kClassicOnlyInterface, err), static_cast<int>(CAN_MTU)) << "errno " << err;
  SocketCanOptions o = options(true);
  o.interface_name = kClassicOnlyInterface;
  SocketCanBus bus;
  EXPECT_FALSE(bus.open(o));
  EXPECT_FALSE(bus.is_open());
  EXPECT_GT(std::strlen(bus.last_error()), 0U);
  // Classic frames on it are fine.
  o.fd_frames = false;
  EXPECT_TRUE(bus.open(o)) << bus.last_error();
}

// --- Interface taken down and up (ip link set down / up) ------------------------------------

/// Sets `name` up or down (SIOCSIFFLAGS, as ip link set does); errno on failure, else 0.
int set_interface_up(const char* name, bool up) {
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return errno;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name, IFNAMSIZ - 1);
  int err = ::ioctl(s, SIOCGIFFLAGS, &ifr) == 0 ? 0 : errno;
  if (err == 0) {
    ifr.ifr_flags = static_cast<short>(up ? (ifr.ifr_flags | IFF_UP) : (ifr.ifr_flags & ~IFF_UP));
    err = ::ioctl(s, SIOCSIFFLAGS, &ifr) == 0 ? 0 : errno;
  }
  ::close(s);
  return err;
}

// vcan has no error counters and never goes bus-off; an interface taken down is the closest it
// gets. While it is down every send is refused (counted tx_network_down, never would-block),
// each socket gets one ENETDOWN report (taken and counted, not handed out as a lost wait or a
// lost frame, also when first met after the interface is up again), poll() does not keep
// returning on it, and once it is up the same sockets carry frames again.
TEST_F(SocketCanBusTest, InterfaceTakenDownAndUpIsCountedAndTheSocketsCarryOn) {
  if (::if_nametoindex(kDownUpInterface) == 0) {
    GTEST_SKIP() << "no " << kDownUpInterface << ": tests/hal_linux/run_in_vcan.sh creates it inside user-mode Linux";
  }
  SocketCanOptions o = options();
  o.interface_name = kDownUpInterface;
  auto tx = open_bus(o);          // sends while down, then after
  auto rx_poll = open_bus(o);     // waits with wait_readable while down
  auto rx_wait = open_bus(o);     // waits with receive_batch_wait while down
  auto idle = open_bus(o);        // does nothing while down: meets the report after the up
  ASSERT_TRUE(tx->is_open() && rx_poll->is_open() && rx_wait->is_open() && idle->is_open());
  struct UpAgain {
    ~UpAgain() { (void)set_interface_up(kDownUpInterface, true); }
  } up_again;
  const int err = set_interface_up(kDownUpInterface, false);
  if (err == EPERM) GTEST_SKIP() << "not allowed to take " << kDownUpInterface << " down";
  ASSERT_EQ(err, 0) << std::strerror(err);

  const CanFrame f = classic(0x1000AA01U, true, 3, 7);
  EXPECT_FALSE(tx->try_send(f));
  EXPECT_FALSE(tx->try_send(f));
  EXPECT_EQ(tx->counters().frames_tx, 0U);
  EXPECT_EQ(tx->counters().tx_network_down, 2U);
  EXPECT_EQ(tx->counters().tx_errors, 2U);
  EXPECT_EQ(tx->counters().tx_would_block, 0U);
  EXPECT_EQ(tx->error_counters().transmit_rejections, 2U);

  // poll() sees the pending error at once; wait_readable takes it and the next wait waits.
  EXPECT_FALSE(rx_poll->wait_readable(kPollUs));
  EXPECT_EQ(rx_poll->counters().network_down_reports, 1U);
  EXPECT_EQ(rx_poll->counters().rx_errors, 0U);
  constexpr std::uint32_t kQuietUs = 50'000;
  std::uint64_t t0 = now_us();
  EXPECT_FALSE(rx_poll->wait_readable(kQuietUs));
  EXPECT_GE(now_us() - t0, kQuietUs - 1'000U) << "poll() returned early: the error was not taken";
  EXPECT_EQ(rx_poll->counters().wait_timeouts, 1U);

  // A wait meets the report first, takes it and waits its whole time.
  std::array<CanFrame, 4> got{};
  std::array<std::uint64_t, 4> ts{};
  t0 = now_us();
  EXPECT_EQ(rx_wait->receive_batch_wait(got.data(), ts.data(), got.size(), kQuietUs), 0U);
  EXPECT_GE(now_us() - t0, kQuietUs - 1'000U) << "the wait ended on the report";
  EXPECT_EQ(rx_wait->counters().network_down_reports, 1U);
  EXPECT_EQ(rx_wait->counters().rx_errors, 0U);
  EXPECT_EQ(rx_wait->counters().wait_timeouts, 1U);

  ASSERT_EQ(set_interface_up(kDownUpInterface, true), 0);
  // The socket that slept through it: its first send after the up meets the stale report,
  // tries again and sends.
  const CanFrame g = classic(0x1000AA02U, true, 2, 9);
  EXPECT_TRUE(idle->try_send(g));
  EXPECT_EQ(idle->counters().frames_tx, 1U);
  EXPECT_EQ(idle->counters().network_down_reports, 1U);
  EXPECT_EQ(idle->counters().tx_errors, 0U);
  ASSERT_TRUE(tx->try_send(f));
  EXPECT_EQ(tx->counters().frames_tx, 1U);
  for (SocketCanBus* rx : {rx_poll.get(), rx_wait.get()}) {
    const std::vector<CanFrame> after = receive_n<CanFrame>(*rx, 2);
    ASSERT_EQ(after.size(), 2U);
    expect_same(after[0], g, 0);
    expect_same(after[1], f, 1);
    EXPECT_EQ(rx->counters().network_down_reports, 1U);
    EXPECT_EQ(rx->counters().rx_errors, 0U);
  }
  // The idle socket's receive side: the report was taken by its send, so nothing is left.
  const std::vector<CanFrame> idle_got = receive_n<CanFrame>(*idle, 1);
  ASSERT_EQ(idle_got.size(), 1U);
  expect_same(idle_got[0], f, 0);
  EXPECT_EQ(idle->counters().rx_errors, 0U);
}

}  // namespace
}  // namespace fc::hal::linux_host
