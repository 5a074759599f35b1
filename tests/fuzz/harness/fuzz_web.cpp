// libFuzzer harness: web files ("hexweb-web/1"). A web that parses must serialize and parse
// again to the same vertices (what hexweb export and the viewer do with it).
#include "io/web_io.h"
#include "tests/fuzz/harness/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hexweb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = "fuzz-web.json";
  fuzz::expectParsedOrRefused(file, [&] {
    const lattice::Web web = io::webFromJson(text, file);
    fuzz::expectFinite(web.V, "a parsed web");
    lattice::Web again;
    try {
      again = io::webFromJson(io::webToJson(web), file);
    } catch (const std::exception& e) {
      fuzz::finding(std::string("a parsed web does not read back after writing: ") + e.what());
    }
    if (again.V.rows() != web.V.rows() || !(again.V.array() == web.V.array()).all())
      fuzz::finding("a parsed web reads back with other vertices");
  });
  return 0;
}
