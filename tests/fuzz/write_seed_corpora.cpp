// Writes the fuzz targets' seed corpora (tests/fuzz/corpus/<target>/) from the project's
// own encoders, so that the fuzzers start from inputs the code really sees: RawCommand
// frames of encode_raw_command, vehicle-state transfers of encode_vehicle_state and
// encode_vehicle_state_fd, esc.Status transfers of encode_esc_status with RestartNode requests
// of encode_restart_node_request, FlightCommands of encode_flight_command with NodeStatus
// frames of encode_node_status, parameter requests of encode_transfer, candump lines of those frames, the scenario command lines of
// scenario_command_line, and controller segments around hover.
//
//   write_seed_corpora OUT_DIR     (tools/fuzz-smoke --seeds rewrites the committed corpora)
//
// Deterministic: the same files on every run, so a rewrite shows no diff unless an
// encoder changed.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/node_status.hpp"
#include "firmware/protocol/get_node_info.hpp"
#include "firmware/protocol/param_services.hpp"
#include "firmware/protocol/service_transfer.hpp"
#include "firmware/protocol/arming_status.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/restart_node.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "hal/linux/command_line.hpp"
#include "sil/experiment/scenario_options.hpp"
#include "tests/fuzz/frame_stream.hpp"
#include "tests/fuzz/fuzz_can_frame.hpp"

namespace {
namespace fs = std::filesystem;
using namespace fc::protocol;
using fc::fuzz::append_can_frame;
using fc::fuzz::append_record;

class CorpusWriter {
 public:
  CorpusWriter(const fs::path& root, const std::string& target) : dir_(root / target) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void add(const std::string& bytes) {
    char name[32];
    std::snprintf(name, sizeof name, "seed_%02d", count_++);
    std::FILE* f = std::fopen((dir_ / name).c_str(), "wb");
    if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
      std::fprintf(stderr, "write_seed_corpora: cannot write %s\n", (dir_ / name).c_str());
      std::exit(1);
    }
    std::fclose(f);
  }
  int count() const { return count_; }

 private:
  fs::path dir_;
  int count_ = 0;
};

template <typename T>
void put(std::string& out, T v) {
  const auto* p = reinterpret_cast<const char*>(&v);
  out.append(p, sizeof v);
}

/// take_scalar's raw-bits class (kind 0) for a float.
void put_raw_float(std::string& out, float v) {
  out.push_back(0);
  put(out, v);
}
template <typename T>
void put_raw_scalar(std::string& out, T v) {
  out.push_back(0);
  put(out, v);
}

fc::VehicleState<double> helix_state(int k) {
  // A point on the paper's helix and its derivative, with a tilt and a rate, so that every
  // field carries a non-trivial code.
  const double t = 0.37 * k;
  fc::VehicleState<double> s;
  s.position_m = {2.0 * std::cos(t), 2.0 * std::sin(t), -1.0 - 0.1 * t};
  s.velocity_m_s = {-0.6 * std::sin(t), 0.6 * std::cos(t), -0.1};
  s.euler_rad = {0.05 * std::sin(3 * t), -0.04 * std::cos(2 * t), 0.3 * t - 2.0};
  s.body_rate_rad_s = {0.2 * std::cos(t), -0.1, 0.3};
  return s;
}

void raw_command_corpus(const fs::path& root) {
  CorpusWriter w(root, "raw_command");
  const std::vector<std::array<float, 4>> speeds = {
      {0, 0, 0, 0},       {60, 60, 60, 60},        {248.2F, 250.1F, 249.0F, 251.3F}, {500, 500, 500, 500},
      {-1, 600, 0.5F, 499.99F}, {std::numeric_limits<float>::quiet_NaN(), 100, std::numeric_limits<float>::infinity(), 1e-40F}};
  std::uint8_t tid = 0;
  for (const auto& sp : speeds) {
    for (const std::uint8_t flags : {std::uint8_t{0}, std::uint8_t{4 | 8}}) {
      fc::RotorCommand<float> cmd;
      for (std::size_t i = 0; i < 4; ++i) cmd.rotor_speed_rad_s[i] = sp[i];
      const CanFrame f = encode_raw_command(cmd, RawCommandScaling{}, tid++, kFlightControllerNodeId);
      std::string s;
      s.push_back(static_cast<char>(flags));
      append_can_frame(s, f);
      if ((flags & 4U) != 0) put_raw_float(s, flags == 12 && sp[0] == 0 ? 1e-36F : 400.0F);
      for (float v : sp) put_raw_float(s, v);
      if ((flags & 8U) != 0) put_raw_float(s, 500.0F);
      s.push_back(static_cast<char>(tid));
      w.add(s);
    }
  }
  std::printf("raw_command: %d\n", w.count());
}

void arming_status_corpus(const fs::path& root) {
  CorpusWriter w(root, "arming_status");
  std::uint8_t tid = 0;
  for (const std::uint8_t status : {kArmingStatusDisarmed, kArmingStatusFullyArmed, std::uint8_t{7}}) {
    for (const std::uint8_t flags : {std::uint8_t{0}, std::uint8_t{4}}) {
      const CanFrame f = encode_arming_status(status, tid++, kFlightControllerNodeId);
      std::string s;
      s.push_back(static_cast<char>(flags));
      append_can_frame(s, f);
      if ((flags & 4U) != 0) s.push_back(static_cast<char>(kFlightControllerNodeId));
      s.push_back(static_cast<char>(status));
      s.push_back(static_cast<char>(tid));
      s.push_back(static_cast<char>(kFlightControllerNodeId - 1));
      w.add(s);
    }
  }
  std::printf("arming_status: %d\n", w.count());
}

void classic_receiver_corpus(const fs::path& root) {
  CorpusWriter w(root, "vehicle_state_receiver");
  for (int variant = 0; variant < 12; ++variant) {
    std::string s;
    s.push_back(static_cast<char>(variant == 5 ? 0x0B : 0));  // variant 5: 500 us transfer timeout
    const int transfers = 2 + variant % 4;
    for (int k = 0; k < transfers; ++k) {
      fc::VehicleState<double> state = helix_state(variant * 7 + k);
      if (variant == 3 && k == 1) state.euler_rad[0] = std::numeric_limits<double>::quiet_NaN();  // invalid code
      if (variant == 4 && k == 1) state.position_m[2] = 40.0;  // out of range: invalid code
      const auto tid = static_cast<std::uint8_t>(variant == 6 && k == 1 ? 0 : k);  // 6: duplicate transfer ID
      CanFrame frames[kVehicleStateFrameCount];
      const std::size_t n = encode_vehicle_state(state, tid, kPlantNodeId, frames, kVehicleStateFrameCount);
      for (std::size_t i = 0; i < n; ++i) {
        if (variant == 7 && k == 1 && i == 1) continue;  // a lost frame
        CanFrame f = frames[i];
        if (variant == 8 && k == 0 && i == 2) f.data[3] ^= 0x10;  // a flipped bit: bad CRC
        const std::uint16_t step = i == 0 ? 1000 : 120;
        append_record(s, to_any(f), step, fc::fuzz::kClassicData, variant == 9 && k == 1 && i == 0);
        if (variant == 10 && i == 1) append_record(s, to_any(f), 10, fc::fuzz::kClassicData);  // delivered twice
      }
      if (variant == 11) {  // a RawCommand frame between transfers
        const CanFrame cmd = encode_raw_command(fc::RotorCommand<float>{}, RawCommandScaling{}, 0, kFlightControllerNodeId);
        append_record(s, to_any(cmd), 50, fc::fuzz::kClassicData);
      }
    }
    w.add(s);
  }
  std::printf("vehicle_state_receiver: %d\n", w.count());
}

void fd_receiver_corpus(const fs::path& root) {
  CorpusWriter w(root, "vehicle_state_fd_receiver");
  for (int variant = 0; variant < 15; ++variant) {
    std::string s;
    s.push_back(0);                               // default config
    s.push_back(variant >= 13 ? 1 : 0);           // reseal mode: the frames' CRCs rewritten by the harness
    const int transfers = 2 + variant % 3;
    for (int k = 0; k < transfers; ++k) {
      fc::VehicleState<double> state = helix_state(variant * 5 + k);
      if (variant == 3 && k == 1) state.velocity_m_s[0] = 150.0;  // beyond the limits: NaN on the wire
      if (variant == 4) state.euler_rad[0] = 1.5707963267948966;  // at the roll limit
      const auto tid = static_cast<std::uint8_t>(variant == 5 && k == 1 ? 0 : k);
      std::uint64_t sample_us = 1000U * static_cast<std::uint64_t>(k + 1);
      if (variant == 6 && k == 1) sample_us = 500;  // sample time backwards
      if (variant == 7 && k == 1) sample_us = 1000;  // a repeated sample
      if (variant == 8) sample_us = kVehicleStateFdMaxSampleTimeUs - 5 + static_cast<std::uint64_t>(k);
      // Sample time ahead by more than elapsed + margin (rejected), then within it (taken).
      if (variant == 14) sample_us = k == 1 ? 1000U + 1000U + kVehicleStateFdSampleTimeAheadMarginUs + 1U : 1000U * (k + 1U);
      CanAnyFrame f;
      encode_vehicle_state_fd(state, sample_us, tid, kPlantNodeId, f);
      if (variant == 9 && k == 1) f.fd = false;
      if (variant == 10 && k == 1) f.length = 48;
      if (variant == 12 && k == 1) f.data[6] ^= 0x80U;  // one bit flipped: bad_crc
      if (variant == 13 && k == 1) f.data[7] ^= 0x01U;  // the same behind a rewritten CRC: taken
      append_record(s, f, 1000, fc::fuzz::kFdData);
      if (variant == 11) {
        const CanFrame cmd = encode_raw_command(fc::RotorCommand<float>{}, RawCommandScaling{}, 0, kFlightControllerNodeId);
        append_record(s, to_any(cmd), 100, fc::fuzz::kFdData);
      }
    }
    w.add(s);
  }
  std::printf("vehicle_state_fd_receiver: %d\n", w.count());
}

// RawIMU and MocapPose streams as the SIL's plant sends them (a pose before every tenth
// IMU sample), with one damage per variant.
void sensor_receivers_corpus(const fs::path& root) {
  CorpusWriter w(root, "sensor_receivers");
  for (int variant = 0; variant < 10; ++variant) {
    std::string s;
    s.push_back(0);  // default IMU config
    s.push_back(0);  // default pose config
    for (int k = 0; k < 12; ++k) {
      const fc::VehicleState<double> state = helix_state(variant * 13 + k);
      const auto t_us = static_cast<std::uint64_t>(1000 * (k + 1));
      if (k % 10 == 0) {
        fc::PoseFix<double> fix;
        fix.position_m = state.position_m;
        const double h = 0.5 * state.euler_rad[2];
        fix.attitude_wxyz = {std::cos(h), 0.0, 0.0, std::sin(h)};
        if (variant == 1) fix.attitude_wxyz[0] *= 1.1;  // not a unit quaternion
        CanAnyFrame p;
        encode_mocap_pose(fix, t_us - 5000U * (k > 0 ? 1U : 0U), static_cast<std::uint8_t>(k / 10), kPlantNodeId, p);
        if (variant == 2) p.length = 64;
        append_record(s, p, 10, fc::fuzz::kFdData);
      }
      fc::ImuSample<double> imu;
      imu.gyro_rad_s = state.body_rate_rad_s;
      imu.specific_force_m_s2 = {0.1 * state.velocity_m_s[0], 0.1 * state.velocity_m_s[1], -9.81};
      imu.valid = !(variant == 3 && k == 4);
      RawImuCovariance cov;
      cov.diagonal = {2.4e-6, 2.4e-6, 2.4e-6, 4.7e-4, 4.7e-4, 4.7e-4};
      const double interval = variant == 4 ? 0.0 : 0.001;  // 4: the float16 fallback
      std::uint64_t stamp = t_us;
      if (variant == 5 && k == 6) stamp = t_us - 3000;  // timestamp backwards
      if (variant == 6 && k == 6) stamp = t_us - 1000;  // a repeated sample
      CanAnyFrame f;
      encode_raw_imu(imu, stamp, interval, cov, static_cast<std::uint8_t>(variant == 7 && k == 5 ? 4 : k), kPlantNodeId, f);
      if (variant == 8 && k == 3) f.fd = false;
      if (variant == 9 && k == 3) f.data[47] = static_cast<std::uint8_t>(3U << 2U);  // covariance count 3
      append_record(s, f, 990, fc::fuzz::kFdData);
    }
    w.add(s);
  }
  std::printf("sensor_receivers: %d\n", w.count());
}

/// esc.Status as the plant sends it (plant_node_main.cpp: ESC i every 100 ms, staggered by
/// 25 ms, one transfer-ID counter for the four, 14.8 V, 298.15 K), each stream with one damage,
/// and between the transfers RestartNode requests from the ground station (good, wrong magic,
/// short, from another node).
void esc_status_corpus(const fs::path& root) {
  CorpusWriter w(root, "esc_status_receiver");
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  for (int variant = 0; variant < 14; ++variant) {
    std::string s;
    s.push_back(static_cast<char>(variant == 5 ? 0x0B : 0));    // 5: 500 us transfer timeout
    s.push_back(static_cast<char>(variant == 12 ? 0x80 : 0));   // 12: armed
    const int transfers = 4 + variant % 3;
    for (int k = 0; k < transfers; ++k) {
      EscStatusMessage m;
      m.error_count = static_cast<std::uint32_t>(variant == 13 ? 0xFFFFFFFFU : k / 4);
      m.voltage_v = 14.8F;
      m.current_a = 0.0F;
      m.temperature_k = 298.15F;
      m.rpm = 2370 + 13 * k;
      m.power_rating_pct = static_cast<std::uint8_t>(50 + k);
      m.esc_index = static_cast<std::uint8_t>(k % 4);
      if (variant == 3 && k == 1) m.voltage_v = kNan;                                      // not measured
      if (variant == 4 && k == 1) m.temperature_k = -1.0F;                                 // invalid value
      if (variant == 4 && k == 2) m.current_a = std::numeric_limits<float>::infinity();    // invalid value
      if (variant == 11 && k == 1) m.esc_index = 4;                                        // unknown ESC
      const auto tid = static_cast<std::uint8_t>(variant == 6 && k == 1 ? 0 : k);          // 6: duplicate transfer ID
      EscStatusFrames frames{};
      const std::size_t n = encode_esc_status(m, tid, kPlantNodeId, frames);
      for (std::size_t i = 0; i < n; ++i) {
        if (variant == 7 && k == 1 && i == 1) continue;  // a lost frame
        CanFrame f = frames[i];
        if (variant == 8 && k == 0 && i == 2) f.data[0] ^= 0x10;  // a flipped bit: bad CRC
        if (variant == 10 && k == 1 && i == 2) f.dlc = 4;         // a wrong length at the end
        const std::uint16_t step = i == 0 ? 25000 : 120;
        append_record(s, to_any(f), step, fc::fuzz::kClassicData, variant == 9 && k == 1 && i == 0);
        if (variant == 2 && i == 1) append_record(s, to_any(f), 10, fc::fuzz::kClassicData);  // delivered twice
      }
      // RestartNode requests to the flight controller between the statuses.
      const std::uint64_t magic = variant == 1 && k == 0 ? kRestartNodeMagic + 1 : kRestartNodeMagic;
      const std::uint8_t source = variant == 1 && k == 2 ? std::uint8_t{55} : kGroundStationNodeId;
      if (k % 2 == 1 || variant <= 1) {
        CanFrame r = encode_restart_node_request(magic, kFlightControllerNodeId, static_cast<std::uint8_t>(k), source);
        if (variant == 0 && k == 1) r.dlc = 3;  // short
        append_record(s, to_any(r), 300, fc::fuzz::kClassicData);
      }
    }
    w.add(s);
  }
  std::printf("esc_status_receiver: %d\n", w.count());
}

/// FlightCommands as the ground station sends them (ground_station_main.cpp: a kind-none
/// heartbeat every 50 ms, one transfer-ID counter, a mission of arm, takeoff 1 m, go-to, start
/// reference, hold, land, disarm between them), with fc_node's NodeStatus (1 s) and a plant
/// frame in between; each stream with one damage.
void flight_command_corpus(const fs::path& root) {
  CorpusWriter w(root, "flight_command_receiver");
  struct Step {
    std::uint8_t kind;
    std::uint8_t reference;
    std::array<std::int16_t, 3> position;
  };
  const Step mission[] = {{1, 0, {0, 0, 0}},       {4, 0, {0, 0, -256}}, {6, 0, {512, -384, -256}},
                          {7, 2, {0, 0, 0}},       {5, 0, {0, 0, 0}},    {8, 0, {0, 0, 0}},
                          {2, 0, {0, 0, 0}}};
  for (int variant = 0; variant < 12; ++variant) {
    std::string s;
    std::uint8_t tid = 0;
    std::uint8_t status_tid = 0;
    int k = 0;
    for (const Step& st : mission) {
      for (int beat = 0; beat < 2; ++beat, ++k) {
        FlightCommandMessage m;
        m.target_node_id = kFlightControllerNodeId;
        if (beat == 1) {
          m.kind = st.kind;
          m.reference = st.reference;
          m.position_code = st.position;
        }
        if (variant == 1 && k == 3) m.target_node_id = 11;                         // another node
        if (variant == 2 && k == 5) m.position_code[1] = -8192;                    // invalid position
        if (variant == 3 && k == 7) m.kind = 9;                                    // unknown kind (no clamp: 4 bits)
        if (variant == 4 && k == 7) m.reference = 6;                               // unknown reference
        CanFrame f = encode_flight_command(m, tid, variant == 5 && k == 2 ? std::uint8_t{101} : kGroundStationNodeId);
        if (variant == 3 && k == 7) dsdl_write_unsigned(f.data.data(), 7, 7, 9, 4);  // the encoder masks: write 9
        if (variant == 4 && k == 7) dsdl_write_unsigned(f.data.data(), 7, 11, 6, 3);
        if (variant == 6 && k == 4) f.dlc = 7;                                     // short
        if (variant == 7 && k == 6) f.data[7] |= 0x20U;                            // toggle set
        if (variant == 8 && k == 8) f.extended = false;                            // an 11-bit frame
        if (variant == 10 && k == 1) f.data[7] &= 0x7FU;                           // start bit cleared
        append_record(s, to_any(f), 50000, fc::fuzz::kClassicData, variant == 11 && k == 9);
        if (variant == 9 && k == 4) append_record(s, to_any(f), 30, fc::fuzz::kClassicData);  // retransmitted
        if (!(variant == 0 && k == 10)) tid = next_transfer_id(tid);  // 0: the same ID again, 50 ms later
        if (k % 4 == 0) {
          NodeStatusMessage n;
          n.uptime_s = static_cast<std::uint32_t>(k / 4);
          n.health = variant == 2 ? NodeHealth::kWarning : NodeHealth::kOk;
          n.mode = k == 0 ? NodeMode::kInitialization : NodeMode::kOperational;
          n.vendor_specific_status_code = static_cast<std::uint16_t>(0x0100U * static_cast<unsigned>(k));
          CanFrame ns = encode_node_status(n, status_tid++, kFlightControllerNodeId);
          if (variant == 6 && k == 8) ns.dlc = 6;
          append_record(s, to_any(ns), 200, fc::fuzz::kClassicData);
        }
        if (k == 5) {
          fc::RotorCommand<float> hover;
          hover.rotor_speed_rad_s.fill(248.0F);
          append_record(s, to_any(encode_raw_command(hover, RawCommandScaling{}, 3, kFlightControllerNodeId)), 100,
                        fc::fuzz::kClassicData);
        }
      }
    }
    w.add(s);
  }
  std::printf("flight_command_receiver: %d\n", w.count());
}

/// Parameter requests as the ground station sends them (ground_station_main.cpp's exchange():
/// encode_transfer as node 100, one transfer-ID counter per service, priority 30, the whole
/// transfer back to back): GetSet by index, past the end and by name, sets of a real and an
/// integer, ExecuteOpcode save, GetNodeInfo; with a plant frame in between; each stream with
/// one damage. The first byte: armed (variant 12), a failing storage (13), node 127 allowed (14).
void service_request_corpus(const fs::path& root) {
  CorpusWriter w(root, "service_request_receiver");
  for (int variant = 0; variant < 16; ++variant) {
    std::string s;
    s.push_back(static_cast<char>(variant == 12 ? 1 : (variant == 13 ? 2 : (variant == 14 ? 4 : 0))));
    std::uint8_t getset_tid = 0;
    std::uint8_t opcode_tid = 0;
    std::uint8_t info_tid = 0;
    for (int k = 0; k < 7; ++k) {
      std::uint8_t buf[kGetSetRequestMaxBytes]{};
      std::size_t n = 0;
      std::uint8_t type = kParamGetSetServiceId;
      std::uint64_t signature = kParamGetSetSignature;
      std::uint8_t* tid = &getset_tid;
      GetSetRequest req;
      switch (k) {
        case 0: req.index = 0; break;                                 // list by index
        case 1: req.index = 300; break;                               // beyond the table: the end
        case 2: req.name = ParamName::of("veh.mass_kg"); break;       // get by name
        case 3:                                                       // set a real
          req.name = ParamName::of("fm.state_timeout_s");
          req.value.tag = ParamValueTag::kReal;
          req.value.real = variant == 4 ? 5.0F : 0.08F;               // 4: beyond its maximum
          break;
        case 4:                                                       // set an integer
          req.name = ParamName::of("ctl.law");
          req.value.tag = ParamValueTag::kInteger;
          req.value.integer = variant == 5 ? std::int64_t{1} << 40 : 2;  // 5: beyond int32
          break;
        default: break;
      }
      if (k <= 4) {
        n = encode_getset_request(req, buf, sizeof buf);
      } else if (k == 5) {
        type = kParamExecuteOpcodeServiceId;
        signature = kParamExecuteOpcodeSignature;
        tid = &opcode_tid;
        n = encode_execute_opcode_request(ExecuteOpcodeRequest{variant == 6 ? std::uint8_t{7} : kOpcodeSave, 0}, buf,
                                          sizeof buf);
      } else {
        type = kGetNodeInfoServiceId;
        signature = kGetNodeInfoSignature;
        tid = &info_tid;
        n = variant == 7 ? 1 : 0;  // 7: a GetNodeInfo request with a byte
      }
      const std::uint8_t source = variant == 8 && k == 2 ? std::uint8_t{55} : (variant == 14 ? std::uint8_t{127} : kGroundStationNodeId);
      std::array<CanFrame, 40> frames{};
      const std::size_t count = encode_transfer(make_service_id(ServiceId{30, type, true, kFlightControllerNodeId, source}),
                                                signature, buf, n, *tid, frames);
      *tid = next_transfer_id(*tid);
      for (std::size_t i = 0; i < count; ++i) {
        if (variant == 1 && k == 2 && i == 1) continue;                   // a lost frame
        CanFrame f = frames[i];
        if (variant == 0 && k == 3 && i == 0) f.data[0] ^= 0x01U;         // the first CRC byte (--corrupt-crc)
        if (variant == 2 && k == 3 && i == 1) f.data[f.dlc - 1U] ^= 0x20U;  // wrong toggle
        if (variant == 3 && k == 2 && i + 1 == count) f.dlc = static_cast<std::uint8_t>(f.dlc - 1U);  // short end
        if (variant == 9 && k == 0) f.id = make_service_id(ServiceId{30, type, true, kFlightControllerNodeId, 0});
        if (variant == 10 && k == 4) f.id = make_service_id(ServiceId{30, 12, true, kFlightControllerNodeId, source});
        if (variant == 15 && k == 1) f.data[0] = 0xFF;                    // a garbage single-frame payload
        const std::uint16_t step = i == 0 ? 20000 : (variant == 11 && k == 3 && i == 1 ? 60000 : 150);
        append_record(s, to_any(f), step, fc::fuzz::kClassicData);
        if (variant == 11 && k == 3 && i == 1) append_record(s, to_any(f), 60000, fc::fuzz::kClassicData);  // late
        if (variant == 1 && k == 4 && i == 1) append_record(s, to_any(f), 10, fc::fuzz::kClassicData);   // delivered twice
      }
      if (k == 3) {
        fc::RotorCommand<float> hover;
        hover.rotor_speed_rad_s.fill(248.0F);
        append_record(s, to_any(encode_raw_command(hover, RawCommandScaling{}, 3, kFlightControllerNodeId)), 100,
                      fc::fuzz::kClassicData);
      }
    }
    w.add(s);
  }
  std::printf("service_request_receiver: %d\n", w.count());
}

std::string candump_line(double t, const CanAnyFrame& f, const char* iface = "vcan0") {
  char buf[256];
  int n = std::snprintf(buf, sizeof buf, "(%.6f) %s %08X#%s", t, iface, static_cast<unsigned>(f.id), f.fd ? "#1" : "");
  std::string line(buf, static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < f.length; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    line += buf;
  }
  return line + "\n";
}

void candump_corpus(const fs::path& root) {
  CorpusWriter w(root, "candump_line");
  const double t0 = 1765900000.123456;  // a Unix time, as candump -L writes
  for (int k = 0; k < 6; ++k) {
    CanFrame frames[kVehicleStateFrameCount];
    encode_vehicle_state(helix_state(k), static_cast<std::uint8_t>(k), kPlantNodeId, frames, kVehicleStateFrameCount);
    for (const CanFrame& f : frames) w.add(candump_line(k == 0 ? 0.000123 : t0 + 0.001 * k, to_any(f)));
    CanAnyFrame fd;
    encode_vehicle_state_fd(helix_state(k), 1000U * static_cast<unsigned>(k), static_cast<std::uint8_t>(k), kPlantNodeId, fd);
    w.add(candump_line(t0 + 0.001 * k + 0.0002, fd, k % 2 == 0 ? "vcan0" : "can1"));
  }
  fc::RotorCommand<float> hover;
  hover.rotor_speed_rad_s.fill(248.0F);
  w.add(candump_line(t0, to_any(encode_raw_command(hover, RawCommandScaling{}, 3, kFlightControllerNodeId))));
  w.add("(1765900000.000001) vcan0 123#R\n");
  w.add("(1765900000.000002) vcan0 7FF#DEADBEEF\n");
  w.add("(1765900000.000003) vcan0 12345678#\n");
  std::printf("candump_line: %d\n", w.count());
}

std::string tokens_to_input(const std::string& command_line) {
  std::string s = command_line;
  for (char& c : s) {
    if (c == ' ') c = '\0';
  }
  return s;
}

void command_line_corpus(const fs::path& root) {
  CorpusWriter w(root, "command_line");
  sil::FlightSpec spec;
  w.add(tokens_to_input(sil::scenario_command_line(spec)));
  const std::vector<std::vector<std::string>> edits = {
      {"--sensor-profile", "mocap"}, {"--sensor-profile", "harsh", "--motor-lag-ms", "25"},
      {"--config", "flight", "--reference", "lemniscate"}, {"--mass-scale", "1.1", "--inertia-scale", "1,1.2,0.9"},
      {"--wind", "0.5,-0.2,0", "--wind-step", "3:1,0,0", "--gust-rms-n", "0.2"},
      {"--glitch", "4", "--dropout", "5:0.2", "--kick", "6:0.5,0,0"},
      {"--seed", "42", "--initial-offset", "0.1,0.2,-0.3", "--initial-velocity", "0,0,0.1"},
      {"--sensor-latency-ms", "12", "--sensor-period-ms", "10", "--lift-decay-per-s", "0.01"}};
  for (const auto& e : edits) {
    sil::FlightSpec s;
    for (std::size_t i = 0; i + 1 < e.size(); i += 2) sil::apply_scenario_option(e[i], e[i + 1], s);
    w.add(tokens_to_input(sil::scenario_command_line(s)));
  }
  w.add(tokens_to_input("--interface vcan0 --mode lockstep --duration 30 --out out/sil --through-can"));
  w.add(tokens_to_input("--mode realtime --duration 86400 -h --classic-state"));
  w.add(tokens_to_input("--duration 5e77"));
  w.add(tokens_to_input("--duration 3O --mass-scale -1"));
  std::printf("command_line: %d\n", w.count());
}

void flight_controller_corpus(const fs::path& root) {
  CorpusWriter w(root, "flight_controller");
  // Every law x configuration x precision, each with one segment of a plausible disturbed
  // hover, and a second segment with one garbage channel.
  for (int select = 0; select < 16; ++select) {
    const bool is_double = (select & 8) != 0;
    std::string s;
    s.push_back(static_cast<char>(select));
    // Segment 1: 40 ticks, roll and x position off hover.
    s.push_back(39);
    put<std::uint16_t>(s, (1U << 0) | (1U << 6));
    s.push_back(0);
    if (is_double) {
      put_raw_scalar<double>(s, 0.3);
      put_raw_scalar<double>(s, 0.1);
    } else {
      put_raw_scalar<float>(s, 0.3F);
      put_raw_scalar<float>(s, 0.1F);
    }
    // Segment 2: 20 ticks, garbage in one channel (alternating with clean samples).
    s.push_back(19);
    const int channel = select % 16;
    put<std::uint16_t>(s, static_cast<std::uint16_t>(1U << channel));
    s.push_back(1);
    const int n = channel >= 12 && channel < 15 ? 3 : 1;
    for (int k = 0; k < n; ++k) {
      s.push_back(static_cast<char>(2 + (k % 4)));  // max, denormal, inf, NaN
      if (k % 4 == 1) s.push_back(3);
    }
    w.add(s);
  }
  std::printf("flight_controller: %d\n", w.count());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_seed_corpora OUT_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  raw_command_corpus(root);
  arming_status_corpus(root);
  classic_receiver_corpus(root);
  fd_receiver_corpus(root);
  sensor_receivers_corpus(root);
  esc_status_corpus(root);
  flight_command_corpus(root);
  service_request_corpus(root);
  candump_corpus(root);
  command_line_corpus(root);
  flight_controller_corpus(root);
  return 0;
}
