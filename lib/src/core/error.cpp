#include "dissel/core/error.h"

#include <utility>

namespace dissel {
namespace {
std::string compose(const std::string& source, const std::string& location,
                    const std::string& expected, const std::string& found) {
  std::string message = source;
  if (!location.empty()) message += ": " + location;
  message += ": expected " + expected + ", found " + found;
  return message;
}
}  // namespace

InputError::InputError(std::string source, std::string location, std::string expected,
                       std::string found)
    : std::runtime_error(compose(source, location, expected, found)),
      source_(std::move(source)),
      location_(std::move(location)),
      expected_(std::move(expected)),
      found_(std::move(found)) {}

}  // namespace dissel
