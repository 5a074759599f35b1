// The subcommands of `hexweb`; each returns the process exit code (0 ok, 2 bad input,
// 1 internal failure). io::InputError escapes to main, which prints it and returns 2.
#pragma once

#include <string>

namespace hexweb::app {

struct CommonFlags {
  bool quiet = false;  // no progress on stderr
  bool json = false;   // summary as JSON on stdout
};

int cmdRun(const std::string& job, const std::string& outDir, const CommonFlags& flags);
int cmdCheck(const std::string& web, const std::string& job, const CommonFlags& flags);
int cmdDof(const std::string& job, const CommonFlags& flags);
int cmdPlanar(const std::string& file, const std::string& outDir, const CommonFlags& flags);
int cmdDeform(const std::string& file, const std::string& outDir, const CommonFlags& flags);

}  // namespace hexweb::app
