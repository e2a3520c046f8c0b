// Skin-friction resistance from the ITTC-1957 model-ship correlation line. It gives the
// frictional part of a resistance estimate, to be added to a wave resistance (Michell,
// dissel/hydro/michell.h) with a form factor (1 + k) for the viscous pressure drag.
#pragma once

#include "dissel/core/ship.h"

namespace dissel {

// C_F = 0.075 / (log10 Re - 2)^2 (ITTC 1957; docs/wave-resistance.md). The line is singular
// at Re = 100 and meaningless below it, so Re <= 100 (or a non-finite Re) throws
// InputError("ITTC-1957 friction line", "reynolds", ...).
double ittc57_friction_coefficient(double reynolds);

// R_F = (1 + k) C_F(Re) (1/2) rho U^2 S in newtons, with Re = U L / nu from `water`.
// speed_m_s > 0, length_m > 0, wetted_area_m2 >= 0, form_factor k > -1; the water's density
// and viscosity must be positive. Violations throw InputError("ITTC-1957 friction
// resistance", "<argument>", ...), and so does a Reynolds number <= 100.
double friction_resistance_n(const Water& water, double speed_m_s, double length_m,
                             double wetted_area_m2, double form_factor);

}  // namespace dissel
