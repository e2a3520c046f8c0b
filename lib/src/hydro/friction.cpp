#include "dissel/hydro/friction.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

void require(bool ok, const char* field, const char* expected, double found) {
  if (!ok) throw InputError("ITTC-1957 friction resistance", field, expected, format_number(found));
}

}  // namespace

double ittc57_friction_coefficient(double reynolds) {
  if (!(std::isfinite(reynolds) && reynolds > 100.0)) {
    throw InputError("ITTC-1957 friction line", "reynolds", "a finite Reynolds number > 100",
                     format_number(reynolds));
  }
  const double d = std::log10(reynolds) - 2.0;
  return 0.075 / (d * d);
}

double friction_resistance_n(const Water& water, double speed_m_s, double length_m,
                             double wetted_area_m2, double form_factor) {
  require(std::isfinite(speed_m_s) && speed_m_s > 0.0, "speed_m_s", "a finite speed > 0",
          speed_m_s);
  require(std::isfinite(length_m) && length_m > 0.0, "length_m", "a finite length > 0", length_m);
  require(std::isfinite(wetted_area_m2) && wetted_area_m2 >= 0.0, "wetted_area_m2",
          "a finite area >= 0", wetted_area_m2);
  // k <= -1 would make the viscous resistance vanish or change sign.
  require(std::isfinite(form_factor) && form_factor > -1.0, "form_factor",
          "a finite form factor k > -1", form_factor);
  require(std::isfinite(water.density_kg_m3) && water.density_kg_m3 > 0.0, "water.density_kg_m3",
          "a finite density > 0", water.density_kg_m3);
  require(std::isfinite(water.kinematic_viscosity_m2_s) && water.kinematic_viscosity_m2_s > 0.0,
          "water.kinematic_viscosity_m2_s", "a finite viscosity > 0",
          water.kinematic_viscosity_m2_s);
  const double reynolds = speed_m_s * length_m / water.kinematic_viscosity_m2_s;
  const double dynamic_pressure = 0.5 * water.density_kg_m3 * speed_m_s * speed_m_s;
  return (1.0 + form_factor) * ittc57_friction_coefficient(reynolds) * dynamic_pressure *
         wetted_area_m2;
}

}  // namespace dissel
