// libFuzzer harness: the reference readers that take a path, the input written to a file with
// the extension HEXWEB_FUZZ_EXTENSION: surfaces (".obj", ".stl", ".ply", ".step", ".igs"), or
// boundary curves (".json"). What they return must be usable: finite coordinates, triangle ids
// in range, at least one triangle and at least two curve points.
#include "io/reference_io.h"
#include "tests/fuzz/harness/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hexweb;
  static fuzz::InputFile input(HEXWEB_FUZZ_EXTENSION);
  const std::filesystem::path& file = input.write(data, size);
  fuzz::expectParsedOrRefused(file.string(), [&] {
    if (std::string(HEXWEB_FUZZ_EXTENSION) == ".json") {
      const reference::BoundaryCurve curve = io::readBoundary(file);
      for (const Eigen::Vector3d& p : curve.points()) fuzz::expectFinite(p, "a boundary curve");
      if (curve.points().size() < 2) fuzz::finding("a boundary curve with fewer than 2 points");
      return;
    }
    const reference::Surface surface = io::readSurface(file);
    fuzz::expectFinite(surface.vertices(), "a reference surface");
    const auto& F = surface.triangles();
    if (F.rows() == 0) fuzz::finding("a reference surface without triangles");
    if (F.minCoeff() < 0 || F.maxCoeff() >= surface.vertices().rows())
      fuzz::finding("a reference surface with a triangle id out of range");
  });
  return 0;
}
