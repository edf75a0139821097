# The simulated vehicle ("plant"): the independent truth the controller is judged against.
# It shares no code with the controller: it links only the plain data types of
# firmware/interfaces (fc_interfaces), the standard library and Eigen.
add_library(sil_plant STATIC
  disturbances.cpp
  inertial_sensor_models.cpp
  quadrotor_plant.cpp
  sensor_model.cpp
  vehicle_simulation.cpp
  wind_model.cpp
)
# Users write #include "sil/plant/quadrotor_plant.hpp": the repository root is the include dir.
target_include_directories(sil_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(sil_plant PUBLIC fc_interfaces Eigen3::Eigen PRIVATE fc_warnings)
fc_hot_library(sil_plant)
