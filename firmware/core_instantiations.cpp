// Compiles the control core once per supported scalar type, under the project's full
// warning set (a float build that silently promotes to double fails -Wdouble-promotion).
#include "firmware/app/flight_controller.hpp"
#include "firmware/estimation/inertial_navigation_filter.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/guidance/reference_trajectory.hpp"

namespace fc {
template class FlightController<float>;
template class FlightController<double>;
template struct HelixTrajectory<float>;
template struct HelixTrajectory<double>;
template class ReferenceTrajectory<float>;
template class ReferenceTrajectory<double>;
template class MinimumJerkPath<float>;
template class MinimumJerkPath<double>;
template class InertialNavigationFilter<float>;
template class InertialNavigationFilter<double>;
}  // namespace fc
