// The phase w tau of a periodic reference, reduced to [-pi, pi] before sin and cos (the turn
// count comes from a rounded quotient, so near +-pi the result may overshoot by up to
// 2 pi ulp(w tau / 2 pi): under 0.01 rad below 2^16 turns in float; same angle either way),
// without losing the precision the reduction would cost done naively (derivation §20.5).
//
// Why reduce: sin and cos of a float argument of thousands of radians are exact only in a
// libm that does full range reduction; a table or polynomial (and the coming fixed-point
// type) needs a bounded argument. Why not math::wrap_pi: phase - 2 pi k rounds 2 pi k to an
// ulp of the phase, 1e-4 rad after one hour in float (0.1 mm on a 1 m radius).
// How: w tau = p + e exactly (e from one fma); 2 pi = C1 + C2 with C1 = 201/32, whose 8
// significant bits make k C1 exact for |k| < 2^16 (float; 2^45 in double), so p - k C1 is
// exact (Sterbenz) and only k C2 and the last additions round. The reduced phase is then
// good to a few ulp of pi (about 1e-6 rad in float) for up to 2^16 turns (9.5 days at
// 0.5 rad/s); beyond that the error grows back towards an ulp of the phase. What it cannot
// undo is the quantisation of t_s and tau themselves (float: ulp(3600 s) = 2.4e-4 s).
// One floor and no loop: bounded cost for any finite tau.
#pragma once

#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
T periodic_phase_rad(T angular_rate_rad_s, T tau_s) {
  constexpr T kTwoPiHigh = T(6.28125);                          // 201/32
  constexpr T kTwoPiLow = T(0.00193530717958647692528676656);  // 2 pi - 201/32
  constexpr T kInverseTwoPi = T(0.159154943091895335768883763);
  const T phase = angular_rate_rad_s * tau_s;
  const T product_error = math::fma(angular_rate_rad_s, tau_s, -phase);
  const T turns = math::floor(phase * kInverseTwoPi + T(0.5));
  return ((phase - turns * kTwoPiHigh) - turns * kTwoPiLow) + product_error;
}

}  // namespace fc
