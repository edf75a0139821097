// Instructions per Q31.32 operation on the FPU-less Cortex-M3 (qemu -icount shift=0): the
// worst over a set of inputs across the controller's ranges, for docs/fixed-point.md's
// cost table. Each operation is called through a noipa wrapper on volatile inputs so
// nothing is folded or hoisted; the call and return (about 6 instructions) are included.
#include <cstdint>

#include "firmware/math/scalar_math.hpp"
#include "hal/stm32f405/startup.hpp"
#include "tests/target/instruction_counter.hpp"
#include "tests/target/semihosting.hpp"

namespace {

using fc::Q32;
using fc::target::InstructionCounter;
using fc::target::Line;

// Raw inputs: 1e-4 .. 2.5e5 in magnitude, both signs (Q31.32 raw = value 2^32).
constexpr std::int64_t kInputs[] = {429497LL,       -4294967LL,     2147483648LL,  -3006477107LL, 4294967296LL,
                                    -6442450944LL, 13493037704LL, -21474836480LL, 429496729600LL,
                                    -1073741824000000LL};
volatile std::int64_t g_in[sizeof kInputs / sizeof kInputs[0]];
volatile std::int64_t g_sink;

#define FC_OP1(name, expr)                                   \
  [[gnu::noipa]] std::int64_t name(Q32 a) { return (expr).raw(); }
#define FC_OP2(name, expr)                                   \
  [[gnu::noipa]] std::int64_t name(Q32 a, Q32 b) { return (expr).raw(); }
FC_OP2(op_add, a + b)
FC_OP2(op_mul, a * b)
FC_OP2(op_div, a / b)
FC_OP1(op_sin, fc::math::sin(a))
FC_OP1(op_cos, fc::math::cos(a))
FC_OP2(op_atan2, fc::math::atan2(a, b))
FC_OP1(op_sqrt, fc::math::sqrt(fc::math::abs(a)))
FC_OP1(op_cbrt, fc::math::cbrt(a))
FC_OP1(op_pow23, fc::math::signed_pow_two_thirds(a))
FC_OP1(op_exp, fc::math::exp(a / Q32(1000)))
FC_OP1(op_log, fc::math::log(fc::math::abs(a)))
FC_OP1(op_atanh, fc::math::atanh(a / Q32(1000000)))
FC_OP1(op_asin, fc::math::asin(a / Q32(300000)))
FC_OP1(op_wrap_pi, fc::math::wrap_pi(a))
FC_OP2(op_fma, fc::math::fma(a, b, a))

template <typename F>
void measure(const char* name, std::uint32_t overhead, F f) {
  std::uint32_t worst = 0;
  for (std::size_t i = 0; i < sizeof kInputs / sizeof kInputs[0]; ++i) {
    const Q32 a = Q32::from_raw(g_in[i]);
    const Q32 b = Q32::from_raw(g_in[(i + 3) % (sizeof kInputs / sizeof kInputs[0])]);
    const std::uint32_t t0 = InstructionCounter::now();
    g_sink = f(a, b);
    const std::uint32_t n = InstructionCounter::now() - t0 - overhead;
    worst = n > worst ? n : worst;
  }
  Line().text("op ").text(name).text(" ").u64(worst).emit();
}

}  // namespace

[[noreturn]] void fc::hal::image_main() {
  InstructionCounter::start();
  const std::uint32_t overhead = InstructionCounter::overhead();
  for (std::size_t i = 0; i < sizeof kInputs / sizeof kInputs[0]; ++i) g_in[i] = kInputs[i];
  measure("add", overhead, [](Q32 a, Q32 b) { return op_add(a, b); });
  measure("mul", overhead, [](Q32 a, Q32 b) { return op_mul(a, b); });
  measure("div", overhead, [](Q32 a, Q32 b) { return op_div(a, b); });
  measure("sin", overhead, [](Q32 a, Q32) { return op_sin(a); });
  measure("cos", overhead, [](Q32 a, Q32) { return op_cos(a); });
  measure("atan2", overhead, [](Q32 a, Q32 b) { return op_atan2(a, b); });
  measure("sqrt", overhead, [](Q32 a, Q32) { return op_sqrt(a); });
  measure("cbrt", overhead, [](Q32 a, Q32) { return op_cbrt(a); });
  measure("signed_pow_two_thirds", overhead, [](Q32 a, Q32) { return op_pow23(a); });
  measure("exp_incl_div", overhead, [](Q32 a, Q32) { return op_exp(a); });
  measure("log", overhead, [](Q32 a, Q32) { return op_log(a); });
  measure("atanh_incl_div", overhead, [](Q32 a, Q32) { return op_atanh(a); });
  measure("asin_incl_div", overhead, [](Q32 a, Q32) { return op_asin(a); });
  measure("wrap_pi", overhead, [](Q32 a, Q32) { return op_wrap_pi(a); });
  measure("fma", overhead, [](Q32 a, Q32 b) { return op_fma(a, b); });
  Line().text("done 1").emit();
  fc::target::semihosting_exit(true);
}
