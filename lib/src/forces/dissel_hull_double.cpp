// The potential-flow hull force for double, compiled once here (extern template in
// dissel/forces/dissel_hull.h).
#include "dissel/forces/dissel_hull_evaluate.h"

namespace dissel {
DISSEL_HULL_INSTANCES(, double)
}  // namespace dissel
