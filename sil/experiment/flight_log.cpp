#include "sil/experiment/flight_log.hpp"

namespace sil {

namespace {
constexpr const char* kHeader =
    "t_s,x_m,y_m,z_m,x_ref_m,y_ref_m,z_ref_m,ex_m,ey_m,ez_m,rho_x_m,rho_y_m,rho_z_m,"
    "phi_rad,theta_rad,psi_rad,phi_ref_rad,theta_ref_rad,psi_ref_rad,p_rad_s,q_rad_s,r_rad_s,"
    "w1_rad_s,w2_rad_s,w3_rad_s,w4_rad_s,fdx_true_N,fdy_true_N,fdz_true_N,fdx_est_N,fdy_est_N,fdz_est_N\n";
constexpr const char* kTruthOnlyHeader =
    "t_s,x_m,y_m,z_m,x_ref_m,y_ref_m,z_ref_m,ex_m,ey_m,ez_m,rho_x_m,rho_y_m,rho_z_m,"
    "phi_rad,theta_rad,psi_rad,p_rad_s,q_rad_s,r_rad_s,"
    "w1_rad_s,w2_rad_s,w3_rad_s,w4_rad_s,fdx_true_N,fdy_true_N,fdz_true_N\n";

void put3(std::FILE* f, const std::array<double, 3>& v) { std::fprintf(f, ",%.9g,%.9g,%.9g", v[0], v[1], v[2]); }
}  // namespace

FlightLog::FlightLog(const std::string& path, int every_ticks, Columns columns) : columns_(columns) {
  if (path.empty() || every_ticks <= 0) return;
  every_ticks_ = static_cast<std::uint64_t>(every_ticks);
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return;
  }
  std::fputs(columns_ == Columns::kTruthOnly ? kTruthOnlyHeader : kHeader, file_);
}

FlightLog::~FlightLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void FlightLog::write(const Row& r) {
  std::fprintf(file_, "%.4f", r.t_s);
  put3(file_, r.position_m);
  put3(file_, r.reference_m);
  put3(file_, r.error_m);
  put3(file_, r.rho_m);
  put3(file_, r.euler_rad);
  const bool controller = columns_ == Columns::kTruthAndController;
  if (controller) put3(file_, r.euler_ref_rad);
  put3(file_, r.body_rate_rad_s);
  std::fprintf(file_, ",%.6g,%.6g,%.6g,%.6g", r.rotor_speed_rad_s[0], r.rotor_speed_rad_s[1], r.rotor_speed_rad_s[2],
               r.rotor_speed_rad_s[3]);
  put3(file_, r.disturbance_true_N);
  if (controller) put3(file_, r.disturbance_est_N);
  std::fputc('\n', file_);
}

}  // namespace sil
