// libFuzzer entry point for the stl reader; the work is in fuzz_targets.cpp, shared with
// the regression test that replays the corpus.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return dissel::fuzz_stl(data, size);
}
