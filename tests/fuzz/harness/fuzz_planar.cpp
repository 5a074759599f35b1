// libFuzzer harness: planar web files ("hexweb-planar/1") and deformation files
// ("hexweb-deform/1"); every input goes through both parsers.
#include "io/planar_file.h"
#include "tests/fuzz/harness/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hexweb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path file = fuzz::sourceDir() + "/models/planar/fuzz-planar.json";
  fuzz::expectParsedOrRefused(file.string(), [&] { io::parsePlanarFile(text, file); });
  fuzz::expectParsedOrRefused(file.string(), [&] { io::parseDeformFile(text, file); });
  return 0;
}
