// Uses the installed library: a box barge's exact displaced volume.
#include <cmath>
#include <cstdio>

#include "dissel/geometry/hydrostatics.h"
#include "dissel/geometry/mesh.h"

int main() {
  // A 10 x 4 x 3 m box as 12 outward triangles.
  const double l = 10, b = 4, d = 3;
  dissel::TriangleMesh box;
  box.vertices = {{0, -b / 2, 0}, {l, -b / 2, 0}, {l, b / 2, 0}, {0, b / 2, 0},
                  {0, -b / 2, d}, {l, -b / 2, d}, {l, b / 2, d}, {0, b / 2, d}};
  box.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                   {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  dissel::validate_and_orient(box, "downstream box");
  const auto h = dissel::compute_hydrostatics(box, dissel::Water{}, {1.5, 0, 0, l / 2}, l);
  std::printf("volume %.6f m3\n", h.volume_m3);
  return std::abs(h.volume_m3 - l * b * 1.5) < 1e-9 ? 0 : 1;
}
