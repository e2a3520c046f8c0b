// The Wigley hull, the analytic test hull of ship hydrodynamics: parabolic waterlines and
// sections, y = +-(B/2)(1 - (2 xi / L)^2)(1 - (zeta / T)^2), block coefficient 4/9 and
// waterplane coefficient 2/3. make_wigley lofts it into a closed mesh (wall-sided above
// the design waterline up to the deck) so that hydrostatics and wave codes can be checked
// against exact integrals.
#pragma once

#include "dissel/geometry/mesh.h"

namespace dissel {

struct WigleyParameters {
  double length_m = 0.0;  // L: from the stern (x = 0) to the stem (x = L)
  double beam_m = 0.0;    // B at midships, on the design waterline
  double draft_m = 0.0;   // T: the design waterline is at z = T, the keel at z = 0
  double depth_m = 0.0;   // the deck, at z = depth_m >= T; the sides are vertical above T
  int stations = 41;      // >= 3, uniformly spaced from x = 0 to x = L
  int waterlines = 17;    // >= 1: z levels below the design waterline, uniformly spaced
};

// The hull in the hull frame (x forward from the stern, y to port, z up from the keel):
// for 0 <= x <= L and 0 <= z <= T, with xi = x - L/2 and zeta = z - T, the half-breadth is
// (B/2)(1 - (2 xi / L)^2)(1 - (zeta / T)^2); above T, up to the deck at depth_m, it is held
// at its waterline value. Stations are uniformly spaced: the hull is a polynomial with no
// end singularity, so uniform spacing gives an error uniform along the length, O(h^2) in
// volume; both ends are knife edges. Below the waterline there are `waterlines` levels
// z = T j / waterlines (j = 0 .. waterlines - 1), then the waterline z = T itself, which is
// a grid level exactly, then levels at about the same spacing up to the deck. The closed
// volume is (4/9) L B T + (2/3) L B (depth - T).
//
// Throws InputError("Wigley parameters", "<field>", ...) for a non-positive or non-finite
// dimension, depth_m < draft_m, fewer than 3 stations or fewer than 1 waterline.
TriangleMesh make_wigley(const WigleyParameters& parameters);

}  // namespace dissel
