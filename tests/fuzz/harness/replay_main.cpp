// The driver of the fuzz harnesses when they are not built with libFuzzer (the default gcc
// build, so that the `fuzz` label runs in every build): the same command line as libFuzzer's
// (-runs=N -seed=S -max_total_time=T -timeout=T -artifact_prefix=P, then corpus folders), each
// seed file run as it is, then random mutations of the seeds (byte changes, JSON-ish
// characters, deletions, insertions, truncation) until N runs or T seconds. Not coverage guided:
// the libFuzzer build (-DHEXWEB_FUZZ=ON, clang) is. A crash or a hang (SIGALRM after -timeout
// seconds) writes the input to <artifact_prefix>crash-<run> before the process dies.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

const std::vector<uint8_t>* g_current = nullptr;
char g_artifact[4096] = "crash-input";

// Async-signal-safe: write the input being run, then die with the signal's default action.
void onFatalSignal(int sig) {
  if (g_current) {
    const int fd = ::open(g_artifact, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      const ssize_t ignored = ::write(fd, g_current->data(), g_current->size());
      (void)ignored;
      ::close(fd);
    }
    const char msg[] = "\nhexweb fuzz replay: the failing input was written to ";
    ssize_t ignored = ::write(2, msg, sizeof msg - 1);
    ignored = ::write(2, g_artifact, std::strlen(g_artifact));
    ignored = ::write(2, "\n", 1);
    (void)ignored;
  }
  std::signal(sig, SIG_DFL);
  if (sig == SIGALRM) sig = SIGABRT;  // a hang
  std::raise(sig);
}

std::vector<uint8_t> readAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<uint8_t> mutate(std::vector<uint8_t> b, std::mt19937_64& rng) {
  const char* jsonish = "0123456789#,.-+eE()[]{}\":/ \n";
  auto uniform = [&](size_t n) { return static_cast<size_t>(rng() % std::max<size_t>(n, 1)); };
  const int edits = 1 + static_cast<int>(uniform(8));
  for (int e = 0; e < edits && !b.empty(); ++e) {
    const size_t i = uniform(b.size());
    const double op = std::uniform_real_distribution<double>(0, 1)(rng);
    if (op < 0.4) {
      b[i] = static_cast<uint8_t>(rng());
    } else if (op < 0.65) {
      b[i] = static_cast<uint8_t>(jsonish[uniform(std::strlen(jsonish))]);
    } else if (op < 0.8) {
      b.erase(b.begin() + i, b.begin() + std::min(b.size(), i + 1 + uniform(40)));
    } else if (op < 0.9) {
      std::vector<uint8_t> insert(1 + uniform(12));
      for (auto& c : insert) c = static_cast<uint8_t>(rng());
      b.insert(b.begin() + i, insert.begin(), insert.end());
    } else {
      b.resize(i);
    }
  }
  return b;
}

bool flag(const std::string& arg, const char* name, std::string& value) {
  const std::string prefix = std::string("-") + name + "=";
  if (arg.rfind(prefix, 0) != 0) return false;
  value = arg.substr(prefix.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 1000, seed = 1;
  double maxSeconds = 0;
  unsigned timeout = 60;
  std::string artifactPrefix, value;
  std::vector<std::filesystem::path> seedFiles;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (flag(arg, "runs", value)) {
      runs = std::stol(value);
    } else if (flag(arg, "seed", value)) {
      seed = std::stol(value);
    } else if (flag(arg, "max_total_time", value)) {
      maxSeconds = std::stod(value);
    } else if (flag(arg, "timeout", value)) {
      timeout = static_cast<unsigned>(std::stoul(value));
    } else if (flag(arg, "artifact_prefix", value)) {
      artifactPrefix = value;
    } else if (!arg.empty() && arg[0] == '-') {
      // other libFuzzer flags mean nothing here
    } else if (std::filesystem::is_directory(arg)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(arg))
        if (entry.is_regular_file()) seedFiles.push_back(entry.path());
    } else if (std::filesystem::is_regular_file(arg)) {
      seedFiles.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s is neither a folder nor a file\n", arg.c_str());
      return 2;
    }
  }
  std::sort(seedFiles.begin(), seedFiles.end());
  std::vector<std::vector<uint8_t>> seeds;
  for (const auto& f : seedFiles) seeds.push_back(readAll(f));
  if (seeds.empty()) seeds.emplace_back();  // fuzz from the empty input

  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM})
    std::signal(sig, onFatalSignal);
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  const auto start = std::chrono::steady_clock::now();
  long done = 0;
  for (; done < runs; ++done) {
    if (maxSeconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            maxSeconds)
      break;
    const std::vector<uint8_t> input =
        done < static_cast<long>(seeds.size())
            ? seeds[static_cast<size_t>(done)]
            : mutate(seeds[static_cast<size_t>(rng() % seeds.size())], rng);
    std::snprintf(g_artifact, sizeof g_artifact, "%scrash-%ld", artifactPrefix.c_str(), done);
    g_current = &input;
    ::alarm(timeout);
    LLVMFuzzerTestOneInput(input.data(), input.size());
    ::alarm(0);
    g_current = nullptr;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("replay: %ld runs (%zu seeds, then mutations) in %.1f s, no finding\n", done,
              seeds.size(), seconds);
  return 0;
}
