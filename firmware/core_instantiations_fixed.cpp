// The control core instantiated with the Q31.32 fixed-point scalar (docs/fixed-point.md),
// under the same warning set: every constant the laws write as T(literal) is rounded at
// compile time by Q32's consteval constructor, and a runtime double reaching a law would
// not compile.
#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/guidance/reference_trajectory.hpp"

namespace fc {
template class FlightController<Q32>;
template struct HelixTrajectory<Q32>;
template class ReferenceTrajectory<Q32>;
template class MinimumJerkPath<Q32>;
}  // namespace fc
