// libFuzzer harness: sweep files ("hexweb-sweep/1"), parsed as if in models/sweeps so that the
// base job they name resolves.
#include "io/sweep.h"
#include "tests/fuzz/harness/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hexweb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path file = fuzz::sourceDir() + "/models/sweeps/fuzz-sweep.json";
  fuzz::expectParsedOrRefused(file.string(), [&] { io::parseSweep(text, file); });
  return 0;
}
