// libFuzzer harness: job files ("hexweb-job/1"), parsed as if the file were in models/jobs so
// that its relative references reach the bundled surfaces and curves.
#include "io/job.h"
#include "tests/fuzz/harness/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hexweb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path file = fuzz::sourceDir() + "/models/jobs/fuzz-job.json";
  fuzz::expectParsedOrRefused(file.string(), [&] { io::parseJob(text, file); });
  return 0;
}
