// hexweb-pipeline-run KIND FILE DIR: what `hexweb run|planar|deform FILE -o DIR` writes, through
// the pipeline library alone and from the file's text (loadJobText, parsePlanarFile,
// parseDeformFile), for the test that compares it with the CLI's output (same_outputs.sh).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "io/pipeline/pipeline.h"

int main(int argc, char** argv) {
  using namespace hexweb;
  if (argc != 4) {
    std::cerr << "usage: hexweb-pipeline-run run|planar|deform FILE DIR\n";
    return 2;
  }
  const std::string kind = argv[1];
  std::ifstream in(argv[2]);
  std::stringstream text;
  text << in.rdbuf();
  try {
    if (kind == "run") {
      const pipeline::LoadedJob lj = pipeline::loadJobText(text.str(), argv[2]);
      pipeline::writeRunOutputs(lj, pipeline::runJob(lj), argv[3]);
    } else if (kind == "planar") {
      pipeline::writePlanarOutputs(pipeline::planarWeb(io::parsePlanarFile(text.str(), argv[2])),
                                   argv[3]);
    } else if (kind == "deform") {
      pipeline::writeDeformOutputs(pipeline::deformWeb(io::parseDeformFile(text.str(), argv[2])),
                                   argv[3]);
    } else {
      std::cerr << "hexweb-pipeline-run: unknown kind " << kind << "\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
