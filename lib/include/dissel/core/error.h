// The error types of the toolkit. Bad user input throws InputError, which names the
// file (or other source), the place in it (JSON path, line, field), what was expected
// and what was found. Solver outcomes are returned as summaries, not thrown; internal
// invariants are asserted.
#pragma once

#include <stdexcept>
#include <string>

namespace dissel {

class InputError : public std::runtime_error {
 public:
  // source: a file path, or a description such as "command line".
  // location: a JSON path ("/rudders/0/area_m2"), "line 12", "facet 3", "field x_m"...
  //           may be empty when the fault concerns the whole source.
  InputError(std::string source, std::string location, std::string expected, std::string found);

  const std::string& source() const { return source_; }
  const std::string& location() const { return location_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  std::string source_, location_, expected_, found_;
};

// A run that could not finish (it diverged): the message holds the time and the state. The
// dissel program exits 4 on it, as on every result that cannot be computed.
struct SimulationFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace dissel
