// The right-hand side for Jet13, compiled once here (extern template in dissel/dynamics/rhs.h).
#include "dissel/dynamics/rhs.h"

namespace dissel {
DISSEL_RHS_INSTANCES(, Jet13)
}  // namespace dissel
