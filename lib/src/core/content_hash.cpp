#include "dissel/core/content_hash.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dissel {
namespace {

// The file that holds this code (the program, or the shared library it is linked into, such
// as a Python module): the mapping of /proc/self/maps that contains this function.
std::string code_file() {
  const auto address = reinterpret_cast<std::uintptr_t>(&hash_bytes);
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    std::istringstream in(line);
    std::string range, perms, offset, device, inode, path;
    in >> range >> perms >> offset >> device >> inode;
    std::getline(in >> std::ws, path);
    const std::size_t dash = range.find('-');
    if (dash == std::string::npos || path.empty() || path[0] != '/') continue;
    const auto lo = std::stoull(range.substr(0, dash), nullptr, 16), hi = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (address >= lo && address < hi) return path;
  }
  return "/proc/self/exe";
}

}  // namespace

std::uint64_t hash_bytes(std::string_view bytes) {
  constexpr std::uint64_t k1 = 0x9e3779b97f4a7c15ull, k2 = 0xc2b2ae3d27d4eb4full;
  std::uint64_t h = 0x243f6a8885a308d3ull ^ (bytes.size() * k2);
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + i, 8);
    h ^= w * k1;
    h = ((h << 31) | (h >> 33)) * k2;
  }
  for (; i < bytes.size(); ++i) h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ull;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return h;
}

std::string hash_hex(std::string_view bytes) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_bytes(bytes)));
  return text;
}

const std::string& program_identity() {
  static const std::string identity = [] {
    const std::string path = code_file();
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string content = bytes.str();
    if (!in || content.empty()) return std::string();
    char text[64];
    std::snprintf(text, sizeof text, "program %016llx:%zu", static_cast<unsigned long long>(hash_bytes(content)),
                  content.size());
    return std::string(text);
  }();
  return identity;
}

}  // namespace dissel
