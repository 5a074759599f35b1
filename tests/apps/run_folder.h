// Reading a `hexweb run` output folder in the end-to-end tests.
#pragma once

#include <filesystem>
#include <string>

namespace hexweb::testing {

// The optimized web's file of a run folder: "web-untrimmed.json" / "quality-untrimmed.json" when
// the job trimmed (web.json is then the trimmed result), else the file itself.
inline std::filesystem::path untrimmedOf(const std::filesystem::path& dir,
                                         const std::string& name) {
  const std::filesystem::path p = dir / name;
  const std::filesystem::path u = dir / (p.stem().string() + "-untrimmed" + p.extension().string());
  return std::filesystem::exists(u) ? u : p;
}

}  // namespace hexweb::testing
