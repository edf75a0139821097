// can_fault_bridge: the only path between the plant's interface and the flight
// controller's (two vcan interfaces: plant_node on one, fc_node on the other), injecting
// faults on the frames it forwards (the fault model: bus_fault_model.hpp).
//
//   can_fault_bridge [--plant-interface vcan0] [--fc-interface vcan1] [--seed N]
//       [--direction both|to-fc|to-plant]            (which way the per-frame faults act)
//       [--drop P] [--burst-start P --burst-length N] [--duplicate P] [--reorder P]
//       [--corrupt-payload P] [--corrupt-tail P] [--truncate P]
//       [--delay-us D] [--jitter-us J]
//       [--silence-at-s T --silence-s S]             (every frame lost, both ways)
//       [--babble-id HEX --babble-period-us P --babble-at-s T --babble-s S]
//       [--faults-from-s T]                          (per-frame faults only from T on)
//       [--idle-exit-s S] [--out FILE.json]
//
// Why two interfaces and not one with rewritten IDs: the nodes stay as they fly in the SIL
// (same IDs, same kernel filters, only --interface differs) and nothing reaches one node
// from the other except through the bridge; on one interface every frame would reach both
// sockets anyway and the faults could only be added, never taken away.
//
// Times are wall-clock microseconds since the first frame the bridge saw (in lockstep the
// plant holds the vehicle until the controller arms, 0.5 s of states, so the windows are
// not in flight time there). Delay and jitter keep one FIFO per direction (a CAN
// controller's transmit queue): a frame never overtakes an earlier one; --reorder is the
// fault that does that (the frame is held until the next one of its direction has gone,
// or 20 ms at most).
//
// Babbling node: babble frames (classic, 8 bytes, extended ID babble_id) go out on both
// interfaces every babble_period_us. vcan has no arbitration, so the bridge plays it: when
// the babble saturates the bus (a period no longer than one worst-case babble frame at
// 1 Mbit/s, 160 us), every forwarded frame whose ID is numerically above babble_id (lower
// priority) loses arbitration for the whole babble and is lost (counted as `starved`).
//
// Ends on SIGINT/SIGTERM or after --idle-exit-s (default 5 s) without a frame; writes
// --out (JSON: the options and each direction's counters).
#include <poll.h>
#include <signal.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "firmware/protocol/bus_load.hpp"
#include "hal/linux/command_line.hpp"
#include "hal/linux/socketcan_bus.hpp"
#include "sil/nodes/bus_fault_model.hpp"

namespace {

using fc::hal::linux_host::SocketCanBus;
using fc::protocol::CanAnyFrame;

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

constexpr std::size_t kQueueCapacity = 4096;     // 4 s of one direction's traffic at 1 kHz
constexpr std::uint64_t kReorderHoldMaxUs = 20'000;
constexpr int kReceiveBufferBytes = 8 << 20;

std::uint64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

enum class Which : std::uint8_t { kBoth, kToFc, kToPlant };

struct Options {
  std::string plant_interface = "vcan0", fc_interface = "vcan1", out;
  std::uint64_t seed = 1;
  Which which = Which::kBoth;
  sil::BusFaultRates rates{};
  sil::BusFaultWindows windows{};
  double idle_exit_s = 5.0;
  /// Per-frame faults act only on frames from this time on (e.g. after the controller armed:
  /// a corrupted stop command would otherwise release the plant's launch stand early).
  std::uint64_t faults_from_us = 0;
};

void usage() {
  std::puts(
      "usage: can_fault_bridge [--plant-interface vcan0] [--fc-interface vcan1] [--seed N]\n"
      "         [--direction both|to-fc|to-plant] [--drop P] [--burst-start P --burst-length N]\n"
      "         [--duplicate P] [--reorder P] [--corrupt-payload P] [--corrupt-tail P] [--truncate P]\n"
      "         [--delay-us D] [--jitter-us J] [--silence-at-s T --silence-s S]\n"
      "         [--babble-id HEX --babble-period-us P --babble-at-s T --babble-s S]\n"
      "         [--faults-from-s T] [--idle-exit-s S] [--out FILE.json]");
}

bool probability(std::string_view v, double& out) {
  double p = 0.0;
  if (!fc::hal::linux_host::to_double(v, p) || p < 0.0 || p > 1.0) return false;
  out = p;
  return true;
}

bool seconds_us(std::string_view v, std::uint64_t& out) {
  double s = 0.0;
  if (!fc::hal::linux_host::to_double(v, s) || s < 0.0 || s > 86400.0) return false;
  out = static_cast<std::uint64_t>(s * 1e6);
  return true;
}

bool parse(int argc, char** argv, Options& o) {
  using fc::hal::linux_host::to_long;
  const fc::hal::linux_host::CommandLine cl(argc, argv);
  cl.exit_on_help(usage);
  long n = 0;
  return cl.parse({}, [&](std::string_view name, std::string_view v) {
    if (name == "--plant-interface") {
      o.plant_interface = v;
    } else if (name == "--fc-interface") {
      o.fc_interface = v;
    } else if (name == "--out") {
      o.out = v;
    } else if (name == "--seed") {
      if (!to_long(v, 0, 0x7FFFFFFFL, n)) return false;
      o.seed = static_cast<std::uint64_t>(n);
    } else if (name == "--direction") {
      if (v == "both") o.which = Which::kBoth;
      else if (v == "to-fc") o.which = Which::kToFc;
      else if (v == "to-plant") o.which = Which::kToPlant;
      else return false;
    } else if (name == "--drop") {
      return probability(v, o.rates.drop);
    } else if (name == "--burst-start") {
      return probability(v, o.rates.burst_start);
    } else if (name == "--burst-length") {
      if (!to_long(v, 1, 100'000, n)) return false;
      o.rates.burst_length = static_cast<std::uint32_t>(n);
    } else if (name == "--duplicate") {
      return probability(v, o.rates.duplicate);
    } else if (name == "--reorder") {
      return probability(v, o.rates.reorder);
    } else if (name == "--corrupt-payload") {
      return probability(v, o.rates.corrupt_payload);
    } else if (name == "--corrupt-tail") {
      return probability(v, o.rates.corrupt_tail);
    } else if (name == "--truncate") {
      return probability(v, o.rates.truncate);
    } else if (name == "--delay-us") {
      if (!to_long(v, 0, 2'000'000, n)) return false;
      o.rates.delay_us = static_cast<std::uint32_t>(n);
    } else if (name == "--jitter-us") {
      if (!to_long(v, 0, 2'000'000, n)) return false;
      o.rates.jitter_us = static_cast<std::uint32_t>(n);
    } else if (name == "--silence-at-s") {
      return seconds_us(v, o.windows.silence_start_us);
    } else if (name == "--silence-s") {
      return seconds_us(v, o.windows.silence_length_us);
    } else if (name == "--babble-id") {
      const std::string s(v);
      char* end = nullptr;
      const unsigned long id = std::strtoul(s.c_str(), &end, 16);
      if (s.empty() || end != s.c_str() + s.size() || id > 0x1FFFFFFFUL) return false;
      o.windows.babble_id = static_cast<std::uint32_t>(id);
    } else if (name == "--babble-period-us") {
      if (!to_long(v, 10, 1'000'000, n)) return false;
      o.windows.babble_period_us = static_cast<std::uint32_t>(n);
    } else if (name == "--babble-at-s") {
      return seconds_us(v, o.windows.babble_start_us);
    } else if (name == "--babble-s") {
      return seconds_us(v, o.windows.babble_length_us);
    } else if (name == "--faults-from-s") {
      return seconds_us(v, o.faults_from_us);
    } else if (name == "--idle-exit-s") {
      return fc::hal::linux_host::to_double(v, o.idle_exit_s) && o.idle_exit_s > 0.0;
    } else {
      return false;
    }
    return true;
  });
}

struct Pending {
  std::uint64_t release_us = 0;
  std::uint64_t received_us = 0;
  CanAnyFrame frame{};
};

/// One direction: frames read on `in`, decided by the model, queued, sent on `out`.
class Direction {
 public:
  Direction(const char* name, SocketCanBus& in, SocketCanBus& out, const sil::BusFaultRates& rates, std::uint64_t seed,
            std::uint64_t faults_from_us)
      : name_(name), in_(in), out_(out), model_(rates, seed), clean_(sil::BusFaultRates{}, seed),
        faults_from_us_(faults_from_us) {}

  const char* name() const { return name_; }
  SocketCanBus& in() { return in_; }
  const sil::BusFaultCounters& counters() const { return c_; }

  void receive(const CanAnyFrame& received, std::uint64_t now_us, std::uint64_t bus_t_us,
               const sil::BusFaultWindows& w) {
    ++c_.received;
    CanAnyFrame frame = received;
    // Decide first: every frame draws its numbers whatever the windows say (before
    // faults_from_us through a fault-free model: the faulty one's draws start there).
    const sil::FrameDecision d = bus_t_us >= faults_from_us_ ? model_.decide(frame, c_) : clean_.decide(frame, c_);
    if (w.silent_at(bus_t_us)) {
      ++c_.silenced;
      return;
    }
    if (w.babbling_at(bus_t_us) && babble_saturates(w) && frame.id > w.babble_id) {
      ++c_.starved;
      return;
    }
    if (d.fate != sil::FrameFate::kForward) return;
    if (d.reorder && !holding_) {
      held_ = Pending{0, now_us, frame};
      holding_ = true;
      ++c_.reordered;
      return;
    }
    enqueue(frame, now_us, d.delay_us);
    if (d.duplicate) {
      enqueue(frame, now_us, d.delay_us);
      ++c_.duplicated;
    }
    release_held(now_us, d.delay_us);
  }

  /// Sends what is due; returns the next release time (0: nothing queued).
  std::uint64_t flush(std::uint64_t now_us) {
    if (holding_ && now_us - held_.received_us >= kReorderHoldMaxUs) release_held(now_us, 0);
    std::array<CanAnyFrame, SocketCanBus::kMaxBatch> batch{};
    std::size_t n = 0;
    while (count_ > 0 && queue_[head_].release_us <= now_us && n < batch.size()) {
      const Pending& p = queue_[head_];
      const std::uint64_t delay = now_us > p.received_us ? now_us - p.received_us : 0U;
      c_.total_delay_us += delay;
      if (delay > c_.max_delay_us) c_.max_delay_us = delay;
      batch[n++] = p.frame;
      head_ = (head_ + 1U) % kQueueCapacity;
      --count_;
    }
    if (n > 0) {
      const std::size_t sent = out_.send_batch(batch.data(), n);
      c_.forwarded += sent;
      c_.send_failures += n - sent;
    }
    std::uint64_t next = count_ > 0 ? queue_[head_].release_us : 0U;
    if (holding_) {
      const std::uint64_t held_deadline = held_.received_us + kReorderHoldMaxUs;
      if (next == 0 || held_deadline < next) next = held_deadline;
    }
    return next;
  }

  /// Sends up to one batch of what is queued or held, due or not; true while more is left.
  bool flush_all(std::uint64_t now_us) {
    release_held(now_us, 0);
    for (std::size_t i = 0; i < count_; ++i) queue_[(head_ + i) % kQueueCapacity].release_us = 0;
    flush(now_us);
    return count_ > 0;
  }

  static bool babble_saturates(const sil::BusFaultWindows& w) {
    // One worst-case classic extended frame of 8 bytes at the SIL's nominal 1 Mbit/s.
    return w.babble_period_us <= fc::protocol::extended_frame_worst_case_bits(8) * 1'000'000ULL /
                                     fc::protocol::kSilNominalBitRateBps;
  }

 private:
  void enqueue(const CanAnyFrame& frame, std::uint64_t now_us, std::uint32_t delay_us) {
    if (count_ == kQueueCapacity) {
      ++c_.queue_full;
      return;
    }
    std::uint64_t release = now_us + delay_us;
    if (release < last_release_us_) release = last_release_us_;  // one FIFO: no overtaking
    last_release_us_ = release;
    if (delay_us > 0) ++c_.delayed;
    queue_[(head_ + count_) % kQueueCapacity] = Pending{release, now_us, frame};
    ++count_;
  }

  void release_held(std::uint64_t now_us, std::uint32_t delay_us) {
    if (!holding_) return;
    holding_ = false;
    const std::uint64_t received = held_.received_us;
    enqueue(held_.frame, now_us, delay_us);
    // Its delay counts from when it arrived.
    queue_[(head_ + count_ - 1U) % kQueueCapacity].received_us = received;
  }

  const char* name_;
  SocketCanBus& in_;
  SocketCanBus& out_;
  sil::BusFaultModel model_;
  sil::BusFaultModel clean_;
  std::uint64_t faults_from_us_;
  sil::BusFaultCounters c_{};
  std::array<Pending, kQueueCapacity> queue_{};
  std::size_t head_ = 0, count_ = 0;
  std::uint64_t last_release_us_ = 0;
  Pending held_{};
  bool holding_ = false;
};

void write_counters(std::FILE* f, const Direction& d) {
  const sil::BusFaultCounters& c = d.counters();
  std::fprintf(f,
               "\"%s\": {\"received\": %llu, \"forwarded\": %llu, \"dropped\": %llu, \"burst_dropped\": %llu,"
               " \"silenced\": %llu, \"starved\": %llu, \"duplicated\": %llu, \"reordered\": %llu,"
               " \"corrupted_payload\": %llu, \"corrupted_tail\": %llu, \"truncated\": %llu, \"delayed\": %llu,"
               " \"queue_full\": %llu, \"send_failures\": %llu, \"max_delay_us\": %llu, \"mean_delay_us\": %.1f}",
               d.name(), static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.forwarded),
               static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.burst_dropped),
               static_cast<unsigned long long>(c.silenced), static_cast<unsigned long long>(c.starved),
               static_cast<unsigned long long>(c.duplicated), static_cast<unsigned long long>(c.reordered),
               static_cast<unsigned long long>(c.corrupted_payload), static_cast<unsigned long long>(c.corrupted_tail),
               static_cast<unsigned long long>(c.truncated), static_cast<unsigned long long>(c.delayed),
               static_cast<unsigned long long>(c.queue_full), static_cast<unsigned long long>(c.send_failures),
               static_cast<unsigned long long>(c.max_delay_us),
               c.forwarded > 0 ? static_cast<double>(c.total_delay_us) / static_cast<double>(c.forwarded) : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    usage();
    return 2;
  }
  SocketCanBus plant_bus, fc_bus;
  for (auto [bus, name] : {std::pair{&plant_bus, &o.plant_interface}, std::pair{&fc_bus, &o.fc_interface}}) {
    fc::hal::linux_host::SocketCanOptions so;
    so.interface_name = name->c_str();
    so.fd_frames = true;
    so.error_frames = false;
    so.receive_buffer_bytes = kReceiveBufferBytes;
    if (!bus->open(so)) {
      std::fprintf(stderr, "can_fault_bridge: %s: %s (%s)\n", name->c_str(), bus->last_error(), std::strerror(errno));
      return 1;
    }
  }
  const sil::BusFaultRates none{};
  const bool to_fc_faults = o.which != Which::kToPlant, to_plant_faults = o.which != Which::kToFc;
  // Separate streams per direction: the state's faults do not depend on the commands'.
  Direction to_fc("to_fc", plant_bus, fc_bus, to_fc_faults ? o.rates : none, o.seed * 2U + 1U, o.faults_from_us);
  Direction to_plant("to_plant", fc_bus, plant_bus, to_plant_faults ? o.rates : none, o.seed * 2U + 2U,
                     o.faults_from_us);
  std::array<Direction*, 2> dirs{&to_fc, &to_plant};

  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::array<CanAnyFrame, SocketCanBus::kMaxBatch> frames{};
  std::array<std::uint64_t, SocketCanBus::kMaxBatch> stamps{};
  std::uint64_t t0_us = 0, last_frame_us = monotonic_us(), next_babble_us = 0, babble_sent = 0, babble_failures = 0;
  CanAnyFrame babble{};
  babble.id = o.windows.babble_id;
  babble.length = 8;
  babble.data = {0xBA, 0xBB, 0x1E, 0x00, 0x00, 0x00, 0x00, 0xC0};
  const char* ended_by = "signal";
  // System calls are what a user-mode Linux guest pays for (about 40 us each), so a frame
  // that needs no delay costs one ppoll, one recvmmsg, one clock read and one sendmmsg: it
  // goes out in the same round. (Not the kernel's receive stamp for its time: inside
  // user-mode Linux the realtime stamp converted to the monotonic clock was measured
  // running ahead of it, which held delayed frames far longer than asked.) The clock is
  // read at the top of a round only when something waits for a time (a queued frame, a
  // babble, a hold) or ppoll timed out.
  std::uint64_t now = monotonic_us();
  bool need_clock = false;
  while (g_stop == 0) {
    if (need_clock) now = monotonic_us();
    std::uint64_t next = 0;
    for (Direction* d : dirs) {
      const std::uint64_t r = d->flush(now);
      if (r != 0 && (next == 0 || r < next)) next = r;
    }
    if (t0_us != 0 && o.windows.babbling_at(now - t0_us)) {
      if (next_babble_us == 0) next_babble_us = now;
      // Catch up at most one batch per round: the bus cannot carry more anyway.
      std::array<CanAnyFrame, 16> burst{};
      std::size_t k = 0;
      while (next_babble_us <= now && k < burst.size()) {
        burst[k++] = babble;
        next_babble_us += o.windows.babble_period_us;
      }
      if (next_babble_us <= now) next_babble_us = now + o.windows.babble_period_us;
      for (SocketCanBus* b : {&plant_bus, &fc_bus}) {
        const std::size_t sent = b->send_batch(burst.data(), k);
        babble_sent += sent;
        babble_failures += k - sent;
      }
      if (next == 0 || next_babble_us < next) next = next_babble_us;
    }
    if (t0_us != 0 && now - last_frame_us > static_cast<std::uint64_t>(o.idle_exit_s * 1e6)) {
      ended_by = "idle";
      break;
    }
    const std::uint64_t wait_us = next == 0 ? 50'000U : (next > now ? next - now : 0U);
    need_clock = next != 0 || (t0_us != 0 && o.windows.babble_length_us > 0);
    pollfd fds[2] = {{plant_bus.fd(), POLLIN, 0}, {fc_bus.fd(), POLLIN, 0}};
    const timespec ts{static_cast<time_t>(wait_us / 1'000'000U), static_cast<long>((wait_us % 1'000'000U) * 1000U)};
    const int ready = ppoll(fds, 2, &ts, nullptr);
    if (ready < 0) {
      if (errno == EINTR) continue;
      std::perror("can_fault_bridge: ppoll");
      return 1;
    }
    if (ready == 0) {
      need_clock = true;
      continue;
    }
    for (std::size_t i = 0; i < 2; ++i) {
      // An interface taken down leaves a pending error that ppoll reports (POLLERR, without
      // POLLIN) until it is taken: taken here, or the loop would spin while it is down.
      if ((fds[i].revents & POLLERR) != 0) dirs[i]->in().take_socket_error();
      if ((fds[i].revents & POLLIN) == 0) continue;
      Direction& d = *dirs[i];
      const std::size_t n = d.in().receive_batch(frames.data(), stamps.data(), frames.size());
      if (n == 0) continue;
      now = monotonic_us();
      if (t0_us == 0) t0_us = now;
      last_frame_us = now;
      for (std::size_t k = 0; k < n; ++k) d.receive(frames[k], now, now - t0_us, o.windows);
      d.flush(now);
    }
  }
  // Whatever is still queued goes out (a delayed last command must not be lost by the stop).
  // (Sent now: their delay is counted up to now, what they waited.)
  for (int round = 0; round < 100; ++round) {
    bool queued = false;
    for (Direction* d : dirs) queued = d->flush_all(monotonic_us()) || queued;
    if (!queued) break;
  }
  if (!o.out.empty()) {
    std::FILE* f = std::fopen(o.out.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "can_fault_bridge: cannot write %s\n", o.out.c_str());
      return 1;
    }
    const sil::BusFaultRates& r = o.rates;
    std::fprintf(f,
                 "{\"node\": \"can_fault_bridge\", \"plant_interface\": \"%s\", \"fc_interface\": \"%s\", \"seed\": %llu,"
                 " \"direction\": \"%s\", \"ended_by\": \"%s\",\n \"rates\": {\"drop\": %g, \"burst_start\": %g,"
                 " \"burst_length\": %u, \"duplicate\": %g, \"reorder\": %g, \"corrupt_payload\": %g, \"corrupt_tail\": %g,"
                 " \"truncate\": %g, \"delay_us\": %u, \"jitter_us\": %u}, \"faults_from_s\": %.3f,\n",
                 o.plant_interface.c_str(), o.fc_interface.c_str(), static_cast<unsigned long long>(o.seed),
                 o.which == Which::kBoth ? "both" : o.which == Which::kToFc ? "to-fc" : "to-plant", ended_by, r.drop,
                 r.burst_start, r.burst_length, r.duplicate, r.reorder, r.corrupt_payload, r.corrupt_tail, r.truncate,
                 r.delay_us, r.jitter_us, static_cast<double>(o.faults_from_us) * 1e-6);
    const sil::BusFaultWindows& w = o.windows;
    std::fprintf(f,
                 " \"silence\": {\"at_s\": %.3f, \"length_s\": %.3f}, \"babble\": {\"id\": \"%08X\", \"period_us\": %u,"
                 " \"at_s\": %.3f, \"length_s\": %.3f, \"saturates\": %s, \"sent\": %llu, \"send_failures\": %llu},\n ",
                 static_cast<double>(w.silence_start_us) * 1e-6, static_cast<double>(w.silence_length_us) * 1e-6,
                 static_cast<unsigned>(w.babble_id), w.babble_period_us, static_cast<double>(w.babble_start_us) * 1e-6,
                 static_cast<double>(w.babble_length_us) * 1e-6, Direction::babble_saturates(w) ? "true" : "false",
                 static_cast<unsigned long long>(babble_sent), static_cast<unsigned long long>(babble_failures));
    write_counters(f, to_fc);
    std::fprintf(f, ",\n ");
    write_counters(f, to_plant);
    std::fprintf(f, ",\n \"interfaces\": {");
    for (auto [bus, name] : {std::pair{&plant_bus, "plant"}, std::pair{&fc_bus, "fc"}}) {
      const fc::hal::linux_host::SocketCanCounters& b = bus->counters();
      std::fprintf(f, "%s\"%s\": {\"network_down_reports\": %llu, \"tx_network_down\": %llu, \"tx_errors\": %llu,"
                   " \"tx_would_block\": %llu, \"rx_errors\": %llu, \"rx_kernel_drops\": %llu}",
                   bus == &plant_bus ? "" : ", ", name, static_cast<unsigned long long>(b.network_down_reports),
                   static_cast<unsigned long long>(b.tx_network_down), static_cast<unsigned long long>(b.tx_errors),
                   static_cast<unsigned long long>(b.tx_would_block), static_cast<unsigned long long>(b.rx_errors),
                   static_cast<unsigned long long>(b.rx_kernel_drops));
    }
    std::fprintf(f, "}}\n");
    std::fclose(f);
  }
  return 0;
}
