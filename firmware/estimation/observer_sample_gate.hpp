// Admission of one position-loop sample into the HDO or the ESO (docs/derivation.md,
// section 5, "Gaps and the plausibility gate").
//
// Decides, before an observer integrates, whether the sample is
//   rejected: dt_s not finite or not positive, a non-finite input, or (gate on) a velocity
//             error that moved more than max_velocity_error_jump_m_s +
//             max_velocity_error_rate_m_s2 * (time since the last accepted sample)
//             from the last accepted one; the observer keeps its state;
//   a gap:    (max_step_s > 0) the time since the last accepted sample exceeds
//             max_step_s; the observer propagates its disturbance model exactly and
//             re-anchors instead of taking one Euler step over the gap;
//   a step:   an ordinary Euler step.
// Time of rejected samples (finite, positive dt_s) is carried to the next accepted one,
// so the gate widens and the gap rule sees the real elapsed time. With max_step_s off the
// step length is dt_s alone, as the paper's code always integrated.
// Failure modes: none; every outcome is counted (rejected_count, gap_count).
#pragma once

#include <cstdint>

#include "firmware/estimation/position_observer_input.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
class ObserverSampleGate {
 public:
  enum class Verdict { kReject, kStep, kGap };

  struct Decision {
    Verdict verdict;
    /// Length of the interval to integrate over [s] (kStep, kGap); 0 for kReject.
    T step_s;
  };

  enum class ConfigureResult { kOk, kInvalidMaxStep, kInvalidJumpGate };

  /// max_step_s = 0 (or +inf) turns gap handling off; max_velocity_error_jump_m_s = 0 turns
  /// the gate off. A gate needs a positive rate: without it a real, lasting change of the
  /// velocity error would be refused for ever.
  ConfigureResult configure(T max_step_s, T max_velocity_error_jump_m_s, T max_velocity_error_rate_m_s2) {
    if (!(max_step_s >= T(0))) return ConfigureResult::kInvalidMaxStep;
    if (!(max_velocity_error_jump_m_s >= T(0)) || !math::is_finite(max_velocity_error_jump_m_s)) {
      return ConfigureResult::kInvalidJumpGate;
    }
    if (max_velocity_error_jump_m_s > T(0) &&
        (!(max_velocity_error_rate_m_s2 > T(0)) || !math::is_finite(max_velocity_error_rate_m_s2))) {
      return ConfigureResult::kInvalidJumpGate;
    }
    max_step_s_ = max_step_s;
    max_jump_m_s_ = max_velocity_error_jump_m_s;
    max_rate_m_s2_ = max_velocity_error_rate_m_s2;
    reset();
    return ConfigureResult::kOk;
  }

  /// Forgets the time carried over; the counters persist (they count a flight's events).
  void reset() {
    last_accepted_velocity_error_m_s_.setZero();
    carried_time_s_ = T(0);
  }

  /// The sample the observer was started from is the first accepted one.
  void anchor(const Vec3<T>& velocity_error_m_s) {
    last_accepted_velocity_error_m_s_ = velocity_error_m_s;
    carried_time_s_ = T(0);
  }

  Decision judge(const PositionObserverInput<T>& in, T dt_s) {
    if (!math::is_finite(dt_s) || !(dt_s > T(0))) return reject();
    if (!math::all_finite(in.known_acceleration_m_s2) || !math::all_finite(in.velocity_error_m_s)) {
      carried_time_s_ += dt_s;
      return reject();
    }
    const T elapsed_s = carried_time_s_ + dt_s;
    if (max_jump_m_s_ > T(0)) {
      const T allowed_m_s = max_jump_m_s_ + max_rate_m_s2_ * elapsed_s;
      const Vec3<T> change = in.velocity_error_m_s - last_accepted_velocity_error_m_s_;
      if (!(change.cwiseAbs().maxCoeff() <= allowed_m_s)) {
        carried_time_s_ = elapsed_s;
        return reject();
      }
    }
    last_accepted_velocity_error_m_s_ = in.velocity_error_m_s;
    carried_time_s_ = T(0);
    if (!gap_handling_on()) return {Verdict::kStep, dt_s};
    if (elapsed_s > max_step_s_) {
      ++gap_count_;
      return {Verdict::kGap, elapsed_s};
    }
    return {Verdict::kStep, elapsed_s};
  }

  bool gap_handling_on() const { return max_step_s_ > T(0) && math::is_finite(max_step_s_); }
  std::uint32_t rejected_count() const { return rejected_count_; }
  std::uint32_t gap_count() const { return gap_count_; }

 private:
  Decision reject() {
    ++rejected_count_;
    return {Verdict::kReject, T(0)};
  }

  T max_step_s_ = T(0);
  T max_jump_m_s_ = T(0);
  T max_rate_m_s2_ = T(0);
  Vec3<T> last_accepted_velocity_error_m_s_ = Vec3<T>::Zero();
  T carried_time_s_ = T(0);
  std::uint32_t rejected_count_ = 0;
  std::uint32_t gap_count_ = 0;
};

}  // namespace fc
