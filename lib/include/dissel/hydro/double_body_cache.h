// A content-addressed on-disk cache of solved double bodies (hydro/double_body.h), the
// costly part of the potential-flow hull's precompute (about 85 % of it: the influence
// assembly, the LU and the second pass), so that a second process on the same ship does not
// redo it (docs/dissel-hull.md, "The precompute cache").
//
// An entry is keyed by everything the solution depends on: the hull mesh (every vertex and
// triangle, bit for bit), the rest placement, the reference point, the density, the solver
// options, and the program itself (a hash of the binary that holds this code, so that a
// rebuilt program never reads what another build computed). The key is stored whole in the
// entry and compared byte for byte on reading, with a checksum over the entry: the file name
// (a hash of the key) only says where to look. An entry that is unreadable, truncated,
// corrupt, from another format or for another key is rebuilt and overwritten, never used.
// Entries are written atomically (io/atomic_file.h), so processes running side by side (a
// sweep, ctest -j) may share the folder; the folder keeps the newest 32 entries.
//
// The cache is off unless a program turns it on (the dissel command does, unless --no-cache):
// a library user's process writes nothing to disk by default.
#pragma once

#include <string>

#include "dissel/hydro/double_body.h"

namespace dissel {

struct HullCacheSettings {
  bool enabled = false;
  std::string directory;  // created on first write
  bool progress = false;  // one line on stderr when a double body is solved or read
};

// Process-wide; safe to call from any thread.
void set_hull_cache(const HullCacheSettings& settings);
HullCacheSettings hull_cache();

// The user's cache folder: $DISSEL_CACHE_DIR, else $XDG_CACHE_HOME/dissel, else
// $HOME/.cache/dissel; empty when none of them is set.
std::string default_hull_cache_directory();

// solve_double_body, through the cache when it is enabled (otherwise exactly
// solve_double_body). A cache that cannot be written is reported on stderr once per process
// and the solution is returned all the same.
DoubleBody solve_double_body_cached(const TriangleMesh& hull, const Placement<double>& rest,
                                    const Eigen::Vector3d& reference_point, double density_kg_m3,
                                    const DoubleBodyOptions& options = {});

}  // namespace dissel
