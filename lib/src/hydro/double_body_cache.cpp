#include "dissel/hydro/double_body_cache.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "dissel/core/content_hash.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"

namespace dissel {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kMagic = "dissel double body\n";
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint32_t kByteOrder = 0x01020304u;

constexpr int kMaxEntries = 32;  // the newest entries a folder keeps

std::mutex settings_mutex;
HullCacheSettings settings_value;

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_doubles(const double* p, std::size_t n) {
    bytes_.append(reinterpret_cast<const char*>(p), n * sizeof(double));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  template <int R, int C>
  void put_matrix(const Eigen::Matrix<double, R, C>& m) {
    put_doubles(m.data(), std::size_t(m.size()));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  void get_doubles(double* p, std::size_t n) { std::memcpy(p, take(n * sizeof(double)), n * sizeof(double)); }
  std::string_view get_view(std::size_t n) { return {take(n), n}; }
  template <int R, int C>
  void get_matrix(Eigen::Matrix<double, R, C>& m) {
    get_doubles(m.data(), std::size_t(m.size()));
  }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  const char* take(std::size_t n) {
    if (n > left()) throw std::runtime_error("truncated");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

std::string key_of(const TriangleMesh& hull, const Placement<double>& rest, const Eigen::Vector3d& reference_point,
                   double density_kg_m3, const DoubleBodyOptions& options) {
  Writer w;
  w.put_string(program_identity());
  w.put<std::uint64_t>(hull.vertices.size());
  for (const auto& v : hull.vertices) w.put_matrix(Eigen::Vector3d(v));
  w.put<std::uint64_t>(hull.triangles.size());
  for (const auto& t : hull.triangles) w.put<std::int64_t>(t[0]), w.put<std::int64_t>(t[1]), w.put<std::int64_t>(t[2]);
  w.put_matrix(Eigen::Matrix3d(rest.rotation));
  w.put_matrix(Eigen::Vector3d(rest.translation));
  w.put_matrix(Eigen::Vector3d(reference_point));
  w.put(density_kg_m3);
  w.put(options.panel.far_field_ratio);
  w.put<std::uint8_t>(options.panel.curvature_correction);
  w.put(options.panel.feature_angle_rad);
  w.put(options.sliver_area_ratio);
  w.put<std::uint8_t>(options.use_symmetry);
  return std::move(w.bytes());
}

std::string payload_of(const DoubleBody& b) {
  Writer w;
  const std::size_t n = b.panels.size();
  w.put<std::uint8_t>(b.mirrored);
  w.put<std::uint64_t>(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (const auto& p : b.panels[k]) w.put_matrix(Eigen::Vector3d(p));
    w.put<std::int64_t>(b.parent_triangle[k]);
    w.put_matrix(Eigen::Vector3d(b.centroids[k]));
    w.put_matrix(Eigen::Vector3d(b.normals[k]));
    w.put(b.areas[k]);
    w.put_matrix(b.velocity[k]);
  }
  w.put_matrix(Eigen::Vector3d(b.up));
  w.put(b.offset);
  w.put_matrix(Eigen::Vector3d(b.reference_point));
  w.put_doubles(b.source_strength.data(), std::size_t(b.source_strength.size()));
  w.put_doubles(b.potential.data(), std::size_t(b.potential.size()));
  w.put_matrix(b.added_mass);
  w.put(b.density_kg_m3);
  return std::move(w.bytes());
}

DoubleBody body_of(std::string_view payload, std::size_t hull_triangles) {
  Reader r(payload);
  DoubleBody b;
  b.mirrored = r.get<std::uint8_t>() != 0;
  const auto n = r.get<std::uint64_t>();
  // Each panel takes 9 + 1 + 3 + 3 + 1 + 18 numbers and 12 more of the two 6-column tables.
  if (n == 0 || n > r.left() / (8 * 47)) throw std::runtime_error("an impossible panel count");
  b.panels.resize(n);
  b.parent_triangle.resize(n);
  b.centroids.resize(n);
  b.normals.resize(n);
  b.areas.resize(n);
  b.velocity.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (auto& p : b.panels[k]) r.get_matrix(p);
    const auto parent = r.get<std::int64_t>();
    if (parent < 0 || std::uint64_t(parent) >= hull_triangles) throw std::runtime_error("a panel of no hull triangle");
    b.parent_triangle[k] = int(parent);
    r.get_matrix(b.centroids[k]);
    r.get_matrix(b.normals[k]);
    b.areas[k] = r.get<double>();
    r.get_matrix(b.velocity[k]);
  }
  r.get_matrix(b.up);
  b.offset = r.get<double>();
  r.get_matrix(b.reference_point);
  b.source_strength.resize(Eigen::Index(n), 6);
  b.potential.resize(Eigen::Index(n), 6);
  r.get_doubles(b.source_strength.data(), 6 * n);
  r.get_doubles(b.potential.data(), 6 * n);
  r.get_matrix(b.added_mass);
  b.density_kg_m3 = r.get<double>();
  if (r.left() != 0) throw std::runtime_error("trailing bytes");
  return b;
}

std::string entry_of(const std::string& key, const std::string& payload) {
  Writer w;
  w.bytes().append(kMagic);
  w.put(kFormatVersion);
  w.put(kByteOrder);
  w.put_string(key);
  w.put_string(payload);
  w.put(hash_bytes(std::string_view(w.bytes())));
  return std::move(w.bytes());
}

// The payload of an entry for `key`, or throws runtime_error saying why the entry is unusable.
std::string_view payload_in(std::string_view entry, const std::string& key) {
  if (entry.size() < kMagic.size() + 8 || entry.substr(0, kMagic.size()) != kMagic)
    throw std::runtime_error("not a dissel double-body cache entry");
  std::uint64_t stored_sum;
  std::memcpy(&stored_sum, entry.data() + entry.size() - 8, 8);
  if (stored_sum != hash_bytes(entry.substr(0, entry.size() - 8))) throw std::runtime_error("checksum mismatch");
  Reader r(entry.substr(kMagic.size(), entry.size() - kMagic.size() - 8));
  if (r.get<std::uint32_t>() != kFormatVersion) throw std::runtime_error("another format version");
  if (r.get<std::uint32_t>() != kByteOrder) throw std::runtime_error("another byte order");
  const auto key_size = r.get<std::uint64_t>();
  if (key_size > r.left() || r.get_view(key_size) != key) throw std::runtime_error("computed for another input or program");
  const auto payload_size = r.get<std::uint64_t>();
  if (payload_size != r.left()) throw std::runtime_error("truncated");
  return r.get_view(payload_size);
}

// Keeps the newest kMaxEntries entries of the folder.
void prune(const fs::path& folder) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("double-body-", 0) != 0 || e.path().extension() != ".bin") continue;
    const auto t = fs::last_write_time(e.path(), ec);
    if (!ec) entries.emplace_back(t, e.path());
  }
  if (int(entries.size()) <= kMaxEntries) return;
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = std::size_t(kMaxEntries); i < entries.size(); ++i) fs::remove(entries[i].second, ec);
}

void say(const HullCacheSettings& s, const std::string& line) {
  if (s.progress) std::cerr << "dissel: " << line << std::endl;
}

}  // namespace

void set_hull_cache(const HullCacheSettings& settings) {
  std::lock_guard<std::mutex> lock(settings_mutex);
  settings_value = settings;
}

HullCacheSettings hull_cache() {
  std::lock_guard<std::mutex> lock(settings_mutex);
  return settings_value;
}

std::string default_hull_cache_directory() {
  auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v != nullptr ? std::string(v) : std::string();
  };
  if (const std::string d = env("DISSEL_CACHE_DIR"); !d.empty()) return d;
  if (const std::string d = env("XDG_CACHE_HOME"); !d.empty()) return (fs::path(d) / "dissel").string();
  if (const std::string d = env("HOME"); !d.empty()) return (fs::path(d) / ".cache" / "dissel").string();
  return {};
}

DoubleBody solve_double_body_cached(const TriangleMesh& hull, const Placement<double>& rest,
                                    const Eigen::Vector3d& reference_point, double density_kg_m3,
                                    const DoubleBodyOptions& options) {
  const HullCacheSettings s = hull_cache();
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto solve = [&] { return solve_double_body(hull, rest, reference_point, density_kg_m3, options); };
  if (!s.enabled || s.directory.empty() || program_identity().empty()) {
    say(s, "solving the double body of the potential-flow hull (no cache)");
    return solve();
  }
  const std::string key = key_of(hull, rest, reference_point, density_kg_m3, options);
  char name[64];
  std::snprintf(name, sizeof name, "double-body-%016llx.bin", static_cast<unsigned long long>(hash_bytes(key)));
  const fs::path path = fs::path(s.directory) / name;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    try {
      const std::string entry = read_file(path.string());
      DoubleBody body = body_of(payload_in(entry, key), hull.triangles.size());
      say(s, "potential-flow hull read from the cache (" + path.string() + ")");
      return body;
    } catch (const std::exception& e) {
      if (s.progress)
        std::cerr << "dissel: warning: cache entry " << path.string() << " not used (" << e.what()
                  << "); solving again" << std::endl;
    }
  }
  say(s, "solving the double body of the potential-flow hull (cached in " + s.directory + ")");
  DoubleBody body = solve();
  try {
    fs::create_directories(s.directory);
    write_file_atomic(path.string(), entry_of(key, payload_of(body)));
    prune(s.directory);
    std::ostringstream line;
    line.setf(std::ios::fixed);
    line.precision(1);
    line << "double body of " << body.panels.size() << " panels solved in " << seconds() << " s";
    say(s, line.str());
  } catch (const std::exception& e) {
    static std::once_flag warned;
    std::call_once(warned, [&] {
      std::cerr << "dissel: warning: the hull cache folder " << s.directory << " is not writable (" << e.what()
                << "); going on without it" << std::endl;
    });
  }
  return body;
}

}  // namespace dissel
