// The differentiator of the BNDIC baseline (the paper: "differentiators in Simulink").
// A backward difference through a first-order low-pass, per axis:
//   d_k = d_{k-1} + a ((x_k - x_{k-1}) / dt - d_{k-1}),   a = dt / (tau + dt)
// tau = 5 ms (corner at 200 rad/s, 33x the attitude poles, so it adds about 0.03 rad of
// phase at the 6 rad/s crossover). The first sample only stores x (derivative 0).
// A non-finite sample is rejected (counted) and the last derivative held.
#pragma once

#include <cstdint>

#include "firmware/math/linear_algebra.hpp"

namespace fc {

template <typename T>
class FilteredDifferentiator {
 public:
  struct Params {
    T time_constant_s = T(0.005);
  };

  void configure(const Params& p) {
    params_ = p;
    reset();
  }

  void reset() {
    initialized_ = false;
    previous_.setZero();
    derivative_.setZero();
  }

  const Vec3<T>& update(const Vec3<T>& x, T dt_s) {
    if (!math::all_finite(x) || !(dt_s > T(0))) {
      ++rejected_input_count_;
      return derivative_;
    }
    if (initialized_) {
      const T a = dt_s / (params_.time_constant_s + dt_s);
      derivative_ += a * ((x - previous_) / dt_s - derivative_);
    }
    previous_ = x;
    initialized_ = true;
    return derivative_;
  }

  const Vec3<T>& derivative() const { return derivative_; }
  std::uint32_t rejected_input_count() const { return rejected_input_count_; }

 private:
  Params params_{};
  bool initialized_ = false;
  Vec3<T> previous_ = Vec3<T>::Zero();
  Vec3<T> derivative_ = Vec3<T>::Zero();
  std::uint32_t rejected_input_count_ = 0;
};

}  // namespace fc
