// What every fuzz harness shares (issue 12): the contract of a reader of outside data is that
// any input either parses or is refused with io::InputError (exit 2 in the CLI, the file and
// the field named). Anything else, another exception type, a crash, a hang, NaN in a result,
// is a finding: the harness aborts so that libFuzzer (or replay_main.cpp) keeps the input.
#pragma once

#include <unistd.h>

#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/job.h"

namespace hexweb::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "hexweb fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// Runs `parse`; io::InputError is the expected refusal (its message must name the file).
template <class F>
void expectParsedOrRefused(const std::string& fileName, F&& parse) {
  try {
    parse();
  } catch (const io::InputError& e) {
    const std::string message = e.what();
    if (message.empty()) finding("an InputError without a message");
    if (message.find(fileName) == std::string::npos)
      finding("an InputError that does not name the file " + fileName + ": " + message);
  } catch (const std::exception& e) {
    finding(std::string("an exception other than InputError: ") + e.what());
  }
}

// A file with the fuzz input for the readers that take a path, one per process (libFuzzer
// runs one input at a time), removed at exit.
class InputFile {
 public:
  explicit InputFile(const std::string& extension)
      : path_(std::filesystem::temp_directory_path() /
              ("hexweb-fuzz-" + std::to_string(::getpid()) + extension)) {}
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  const std::filesystem::path& write(const uint8_t* data, size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) finding("cannot write the fuzz input file " + path_.string());
    return path_;
  }

 private:
  std::filesystem::path path_;
};

template <class Derived>
void expectFinite(const Eigen::MatrixBase<Derived>& m, const std::string& what) {
  if (!m.allFinite()) finding(what + " has a non-finite coordinate");
}

inline std::string sourceDir() { return HEXWEB_SOURCE_DIR; }

}  // namespace hexweb::fuzz
