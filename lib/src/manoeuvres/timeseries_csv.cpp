#include "dissel/manoeuvres/timeseries_csv.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "dissel/core/units.h"

namespace dissel {

std::string csv_number(double v) {
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

std::string timeseries_csv(const SimulationModel& model, const SimulationResult& r) {
  std::ostringstream out;
  out << "# dissel time series: ship " << model.ship.name << "\n"
      << "# Frames and signs: docs/frames.md (earth x, y; heading from earth x, positive to port;"
         " roll positive starboard down; rudder positive turns to starboard).\n"
      << "# Forces in the ship frame about the centre of gravity, kN and kN m.\n";
  out << "time_s,x_m,y_m,heading_deg,drift_deg,roll_deg,pitch_deg,heave_m,u_m_s,v_m_s,r_deg_s,"
         "rudder_deg,rudder_order_deg,hull_x_kN,hull_y_kN,hull_k_kNm,hull_n_kNm,rudder_x_kN,"
         "rudder_y_kN,rudder_k_kNm,rudder_n_kNm,propeller_x_kN,hydrostatic_z_kN,hydrostatic_k_kNm,"
         "hydrostatic_m_kNm,roll_damping_kNm\n";
  for (const auto& rec : r.records) {
    const auto& x = rec.state;
    const auto& f = rec.forces;
    const double values[] = {rec.time_s,
                             x(kX),
                             x(kY),
                             x(kYaw) / kDeg,
                             drift_angle(x) / kDeg,
                             x(kRoll) / kDeg,
                             x(kPitch) / kDeg,
                             x(kZ) - model.rest_cog_z_m,
                             x(kU),
                             x(kV),
                             x(kR) / kDeg,
                             x(kRudder) / kDeg,
                             rec.rudder_order_rad / kDeg,
                             f.hull.force.x() / 1e3,
                             f.hull.force.y() / 1e3,
                             f.hull.moment.x() / 1e3,
                             f.hull.moment.z() / 1e3,
                             f.rudder.force.x() / 1e3,
                             f.rudder.force.y() / 1e3,
                             f.rudder.moment.x() / 1e3,
                             f.rudder.moment.z() / 1e3,
                             f.propeller.force.x() / 1e3,
                             f.hydrostatic.force.z() / 1e3,
                             f.hydrostatic.moment.x() / 1e3,
                             f.hydrostatic.moment.y() / 1e3,
                             f.damping.moment.x() / 1e3};
    bool first = true;
    for (double v : values) {
      if (!std::isfinite(v)) throw std::runtime_error("non-finite value in a completed simulation");
      out << (first ? "" : ",") << csv_number(v);
      first = false;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace dissel
