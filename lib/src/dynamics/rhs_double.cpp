// The right-hand side for double, compiled once here (extern template in dissel/dynamics/rhs.h).
#include "dissel/dynamics/rhs.h"

namespace dissel {
DISSEL_RHS_INSTANCES(, double)
}  // namespace dissel
