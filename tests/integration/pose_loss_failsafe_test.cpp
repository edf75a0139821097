// The pose-loss failsafe flown end to end in process: the flight application (mode machine +
// flight controller, float, flight configuration of PPC+NDIC+HDO) on the onboard estimator
// (datasheet ICM-42688-P IMU, motion-capture pose 100 Hz / 5 ms), against the plant over a
// ground plane, judged on the plant's TRUTH. Takeoff from the ground, hover, the helix from the
// hover point; then the pose stops for good. The documented reaction (docs/flight-modes.md
// section 3b): the descent 0.6 s (pose_loss_timeout_s) after the last accepted fix, attitude
// held level from the IMU, down at pose_loss_descent_speed_m_s, rotors stopped once the
// touchdown is confirmed (touchdown_confirm_s), no horizontal drift beyond what the braking and
// the IMU's dead reckoning explain. A 0.5 s dropout, by contrast, is flown through.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "firmware/app/flight_application.hpp"
#include "firmware/estimation/inertial_navigation_filter.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace {

using T = float;
using fc::app::CommandKind;
using fc::app::CommandResult;
using fc::app::FlightMode;
using fc::app::RotorDrive;

constexpr std::uint64_t kTickUs = 1000;
constexpr double kTick_s = 1e-3;

class EstimatorLoop {
 public:
  explicit EstimatorLoop(std::uint64_t seed, bool paper_disturbances = false)
      : vehicle_(scenario(seed, paper_disturbances), fc::VehicleState<double>{}) {
    vehicle_.set_ground(0.0);
    fc::FlightControllerConfig<T> c = fc::FlightControllerConfig<T>::flight();
    c.position_law = fc::PositionLawKind::kPpcNdicHdo;
    c.set_decay_rates(fc::FlightControllerConfig<T>::kFeasibleDecayRates);
    EXPECT_EQ(app_->configure(c, fc::app::FlightModeConfig<T>{}, fc::ReferenceTrajectory<T>::Params{}),
              fc::app::FlightApplication<T>::ConfigureResult::kOk);
    fc::InertialNavigationFilter<T>::Params p{};
    p.dt_s = static_cast<T>(kTick_s);
    p.pose_latency_ticks = 5;
    EXPECT_EQ(filter_->configure(p), fc::InertialNavigationFilter<T>::ConfigureResult::kOk);
    health_.fault_record_unread = false;
    health_.crystal_running = true;
    health_.watchdog_reset_unacknowledged = false;
    health_.parameters_valid = true;
    health_.escs_reporting = true;
    health_.esc_errors_steady = true;
  }

  static sil::VehicleScenario scenario(std::uint64_t seed, bool paper_disturbances) {
    sil::VehicleScenario s;  // the paper's perturbed plant (C_L 5 % below nominal)
    s.seed = seed;
    s.disturbances.enabled = paper_disturbances;
    return s;
  }

  fc::app::FlightModeOutput<T> tick(fc::app::FlightCommand<T> command = {}) {
    const std::uint64_t now_us = tick_ * kTickUs;
    const fc::ImuSample<double> imu = vehicle_.imu_sample();
    fc::PoseFix<double> fix = vehicle_.pose_fix();
    if (pose_cut_) fix.valid = false;
    fc::ImuSample<T> imu_t;
    fc::PoseFix<T> fix_t;
    for (std::size_t i = 0; i < 3; ++i) {
      imu_t.gyro_rad_s[i] = static_cast<T>(imu.gyro_rad_s[i]);
      imu_t.specific_force_m_s2[i] = static_cast<T>(imu.specific_force_m_s2[i]);
      fix_t.position_m[i] = static_cast<T>(fix.position_m[i]);
    }
    for (std::size_t i = 0; i < 4; ++i) fix_t.attitude_wxyz[i] = static_cast<T>(fix.attitude_wxyz[i]);
    imu_t.valid = imu.valid;
    fix_t.valid = fix.valid;
    estimate_ = filter_->update(imu_t, fix_t);

    fc::app::FlightModeInputs<T> in;
    in.now_us = now_us;
    in.has_state = filter_->initialized();
    in.state_time_us = now_us;
    in.state = estimate_;
    in.position_dead_reckoned_us = kTickUs * filter_->ticks_since_accepted_fix();
    in.has_link = true;
    in.link_time_us = now_us;
    in.health = health_;
    in.command = command;
    const auto r = app_->tick(in);
    last_ = r.mode;
    for (std::size_t i = 0; i < 4; ++i) applied_.rotor_speed_rad_s[i] = r.command.rotor_speed_rad_s[i];
    vehicle_.step(applied_);
    ++tick_;
    return last_;
  }

  FlightMode mode() const { return app_->machine().mode(); }
  double time_s() const { return static_cast<double>(tick_) * kTick_s; }

  std::unique_ptr<fc::app::FlightApplication<T>> app_ = std::make_unique<fc::app::FlightApplication<T>>();
  std::unique_ptr<fc::InertialNavigationFilter<T>> filter_ = std::make_unique<fc::InertialNavigationFilter<T>>();
  sil::VehicleSimulation vehicle_;
  fc::app::HealthInputs health_{};
  fc::app::FlightModeOutput<T> last_{};
  fc::VehicleState<T> estimate_{};
  fc::RotorCommand<double> applied_{};
  std::uint64_t tick_ = 0;
  bool pose_cut_ = false;
};

fc::app::FlightCommand<T> command(CommandKind kind) {
  fc::app::FlightCommand<T> c;
  c.kind = kind;
  return c;
}

double tilt_rad(const fc::VehicleState<double>& s) {
  return std::acos(std::cos(s.euler_rad[0]) * std::cos(s.euler_rad[1]));
}

/// On the ground -> arm -> takeoff 1.5 m -> hover -> the helix from the hover point, flown
/// `helix_s` seconds; a refused step is a fatal failure.
void fly_to_helix(EstimatorLoop& loop, double helix_s) {
  // The estimator starts from the first fix; let it settle on the ground for 2 s.
  for (int k = 0; k < 2000; ++k) loop.tick();
  ASSERT_EQ(loop.tick(command(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  fc::app::FlightCommand<T> takeoff = command(CommandKind::kTakeoff);
  takeoff.height_m = 1.5F;
  ASSERT_EQ(loop.tick(takeoff).command_result, CommandResult::kAccepted);
  for (int k = 0; k < 15000 && loop.mode() == FlightMode::kTakeoff; ++k) loop.tick();
  ASSERT_EQ(loop.mode(), FlightMode::kHover);
  for (int k = 0; k < 3000; ++k) loop.tick();
  fc::app::FlightCommand<T> helix = command(CommandKind::kStartReference);
  helix.reference = fc::ReferenceKind::kHelix;
  fc::app::CommandResult started = CommandResult::kNotSettled;
  for (int k = 0; k < 5000 && started != CommandResult::kAccepted; ++k) started = loop.tick(helix).command_result;
  ASSERT_EQ(started, CommandResult::kAccepted);
  for (int k = 0; k < static_cast<int>(helix_s / kTick_s); ++k) loop.tick();
  ASSERT_EQ(loop.mode(), FlightMode::kTrajectory);
}

TEST(PoseLossFailsafe, HalfSecondDropoutIsFlownThrough) {
  EstimatorLoop loop(1);
  fly_to_helix(loop, 5.0);
  const std::uint32_t clamps_before = loop.app_->controller().status().envelope_clamp_count;
  loop.pose_cut_ = true;
  for (int k = 0; k < 500; ++k) loop.tick();
  loop.pose_cut_ = false;
  for (int k = 0; k < 3000; ++k) {
    loop.tick();
    ASSERT_EQ(loop.mode(), FlightMode::kTrajectory) << "at " << loop.time_s() << " s";
  }
  EXPECT_EQ(loop.app_->controller().status().envelope_clamp_count, clamps_before);
  EXPECT_EQ(loop.filter_->counters().position_resets, 0U);
}

struct DescentFigures {
  double loss_to_failsafe_s = -1;  ///< last accepted fix -> failsafe-descent
  double time_to_level_s = -1;     ///< failsafe entry -> true tilt below 2 deg for good
  double min_vz_m_s = 1e9, max_vz_m_s = -1e9;  ///< true vertical speed (down), 2 s after entry to contact
  double entry_height_m = 0, entry_horizontal_speed_m_s = 0;
  double contact_s = -1, stop_s = -1;  ///< the plant's first ground tick; the first all-zero command
  double impact_speed_m_s = 0;
  double horizontal_travel_m = 0;      ///< true, failsafe entry -> contact
  double braking_distance_m = 0;       ///< the loop's largest excursion from |v_h(entry)| on an exact estimate
  double dead_reckoning_m = 0;         ///< integral of |v_est - v_true| (horizontal) over the same time
  double descent_s = 0;
  FlightMode final_mode = FlightMode::kFailsafeDescent;
};

DescentFigures lose_the_pose(std::uint64_t seed, bool paper_disturbances = false) {
  EstimatorLoop loop(seed, paper_disturbances);
  DescentFigures d;
  fly_to_helix(loop, 5.0);
  if (::testing::Test::HasFatalFailure()) return d;
  const fc::app::FlightModeConfig<T>& c = loop.app_->machine().config();
  loop.pose_cut_ = true;
  const double last_fix_s = loop.time_s() - kTick_s * static_cast<double>(loop.filter_->ticks_since_accepted_fix()) - kTick_s;
  double entry_s = -1;
  double entry_x = 0, entry_y = 0;
  double last_tilted_s = -1;
  for (int k = 0; k < 60000; ++k) {
    const double t = loop.time_s();
    const fc::app::FlightModeOutput<T> out = loop.tick();
    const fc::VehicleState<double> truth = loop.vehicle_.truth();
    if (entry_s < 0 && loop.mode() == FlightMode::kFailsafeDescent) {
      entry_s = t;
      d.loss_to_failsafe_s = t - last_fix_s;
      entry_x = truth.position_m[0];
      entry_y = truth.position_m[1];
      d.entry_height_m = -truth.position_m[2];
      d.entry_horizontal_speed_m_s = std::hypot(truth.velocity_m_s[0], truth.velocity_m_s[1]);
      // The PI velocity loop holds the dead-reckoned point: x'' + k_p x' + k_i x = 0, critically
      // damped (k_p = 2 sqrt(k_i)), from x' = v0 reaches at most v0 / (e sqrt(k_i)).
      d.braking_distance_m = d.entry_horizontal_speed_m_s /
                             (std::exp(1.0) * std::sqrt(static_cast<double>(c.pose_loss_horizontal_integral_gain_1_s2)));
      EXPECT_EQ(out.drive, RotorDrive::kAttitudeHeld);
    }
    if (entry_s < 0) continue;
    const bool on_ground = loop.vehicle_.on_ground();
    if (d.contact_s < 0) {
      if (tilt_rad(truth) > 2.0 * M_PI / 180.0) last_tilted_s = t;
      const double ex = static_cast<double>(loop.estimate_.velocity_m_s[0]) - truth.velocity_m_s[0];
      const double ey = static_cast<double>(loop.estimate_.velocity_m_s[1]) - truth.velocity_m_s[1];
      d.dead_reckoning_m += std::hypot(ex, ey) * kTick_s;
      if (t - entry_s >= 2.0 && !on_ground) {
        d.min_vz_m_s = std::fmin(d.min_vz_m_s, truth.velocity_m_s[2]);
        d.max_vz_m_s = std::fmax(d.max_vz_m_s, truth.velocity_m_s[2]);
      }
      if (on_ground) {
        d.contact_s = t;
        d.impact_speed_m_s = loop.vehicle_.max_impact_speed_m_s();
        d.horizontal_travel_m = std::hypot(truth.position_m[0] - entry_x, truth.position_m[1] - entry_y);
        d.descent_s = t - entry_s;
      }
    }
    const bool stopped = loop.applied_.rotor_speed_rad_s[0] == 0.0 && loop.applied_.rotor_speed_rad_s[1] == 0.0 &&
                         loop.applied_.rotor_speed_rad_s[2] == 0.0 && loop.applied_.rotor_speed_rad_s[3] == 0.0;
    if (stopped) {
      d.stop_s = t;
      break;
    }
  }
  d.time_to_level_s = last_tilted_s < 0 ? 0.0 : last_tilted_s + kTick_s - entry_s;
  d.final_mode = loop.mode();
  return d;
}

// Measured, not asserted: the same under the paper's force disturbance, (-1.6, 1.6, -0.8) N
// sin(0.3 pi t) and its torques, which the velocity loops only halve (docs/flight-modes.md 3b).
TEST(PoseLossFailsafe, UnderThePaperDisturbancesMeasured) {
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    const DescentFigures d = lose_the_pose(seed, true);
    if (HasFatalFailure()) return;
    std::printf("paper disturbances, seed %llu: failsafe %.3f s after the last fix; level %.3f s after; vz %.3f..%.3f m/s; "
                "contact %.3f s after entry at %.3f m/s; rotors stopped %.3f s after contact; horizontal travel %.3f m\n",
                static_cast<unsigned long long>(seed), d.loss_to_failsafe_s, d.time_to_level_s, d.min_vz_m_s,
                d.max_vz_m_s, d.descent_s, d.impact_speed_m_s, d.stop_s - d.contact_s, d.horizontal_travel_m);
  }
}

TEST(PoseLossFailsafe, DescendsLevelAtTheConfiguredRateAndStopsOnTouchdown) {
  const fc::app::FlightModeConfig<T> c{};
  const double v_d = static_cast<double>(c.pose_loss_descent_speed_m_s);
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    const DescentFigures d = lose_the_pose(seed);
    if (HasFatalFailure()) return;
    std::printf("seed %llu: failsafe %.3f s after the last fix; level (tilt < 2 deg) %.3f s after; "
                "height %.3f m, horizontal speed %.3f m/s at entry; vz %.3f..%.3f m/s; contact %.3f s after entry "
                "at %.3f m/s; rotors stopped %.3f s after contact; horizontal travel %.3f m "
                "(braking %.3f + dead reckoning %.3f)\n",
                static_cast<unsigned long long>(seed), d.loss_to_failsafe_s, d.time_to_level_s, d.entry_height_m,
                d.entry_horizontal_speed_m_s, d.min_vz_m_s, d.max_vz_m_s, d.descent_s, d.impact_speed_m_s,
                d.stop_s - d.contact_s, d.horizontal_travel_m, d.braking_distance_m, d.dead_reckoning_m);
    // The timeout: the first tick on which the newest accepted fix is older than pose_loss_timeout_s.
    EXPECT_NEAR(d.loss_to_failsafe_s, static_cast<double>(c.pose_loss_timeout_s) + kTick_s, 1.5 * kTick_s);
    // Level: the velocity nulling asks at most pose_loss_tilt_max (10 deg) and the helix
    // flies at ~17 deg at most; the attitude loop settles in well under a second.
    EXPECT_LT(d.time_to_level_s, 3.0);
    // The descent rate, from 2 s after entry (the PI loop's time constant 0.5 s) to contact:
    // v_d +- 0.1 m/s (20 %): the integral takes out the plant's 5 % lift shortfall, the rest
    // is the vertical velocity estimate's drift on the IMU alone.
    EXPECT_GT(d.min_vz_m_s, v_d - 0.1);
    EXPECT_LT(d.max_vz_m_s, v_d + 0.1);
    ASSERT_GT(d.contact_s, 0.0);
    EXPECT_LT(d.impact_speed_m_s, v_d + 0.1);
    // Rotors stopped by the touchdown rule: the contact's deceleration takes the estimate's
    // vertical velocity below touchdown_speed within the 10 ms impact (+ 5 ms latency), then
    // touchdown_confirm_s; 50 ticks of margin for the estimate's approach.
    ASSERT_GT(d.stop_s, 0.0);
    EXPECT_GE(d.stop_s - d.contact_s, static_cast<double>(c.touchdown_confirm_s));
    EXPECT_LE(d.stop_s - d.contact_s, static_cast<double>(c.touchdown_confirm_s) + 0.05);
    EXPECT_EQ(d.final_mode, FlightMode::kDisarmed);
    // Horizontal: no more than the loop's excursion from the entry speed on an exact estimate
    // plus the dead reckoning's own velocity error, integrated (1 cm for the attitude loop's lag).
    EXPECT_LE(d.horizontal_travel_m, d.braking_distance_m + d.dead_reckoning_m + 0.01);
  }
}

}  // namespace
