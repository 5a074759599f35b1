// libFuzzer harness: the Fig. 11 manifest (models/fig11.json, read by hexweb table).
#include "io/fig11_manifest.h"
#include "tests/fuzz/harness/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hexweb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path file = fuzz::sourceDir() + "/models/fuzz-fig11.json";
  fuzz::expectParsedOrRefused(file.string(), [&] { io::parseFig11Manifest(text, file); });
  return 0;
}
