#include "io/output_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "io/job.h"

namespace hexweb::io {

namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> gCounter{0};

// Unique per process and call: "<pid>-<n>".
std::string uniqueSuffix() { return std::to_string(::getpid()) + "-" + std::to_string(gCounter++); }

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

// Writes the whole content and flushes it to disk (a crash must not leave a short file).
void writeWhole(const fs::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, std::string("cannot create the file: ") + std::strerror(errno));
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      fail(path, std::string("cannot write the file: ") + std::strerror(e));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail(path, std::string("cannot write the file: ") + std::strerror(e));
  }
  if (::close(fd) != 0) fail(path, std::string("cannot write the file: ") + std::strerror(errno));
}

bool writableDir(const fs::path& p) { return ::access(p.c_str(), W_OK | X_OK) == 0; }

}  // namespace

void writeFileAtomic(const fs::path& path, const std::string& content) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(path, "expected a file path, got a folder");
  const fs::path tmp =
      path.parent_path() / ("." + path.filename().string() + ".tmp-" + uniqueSuffix());
  try {
    writeWhole(tmp, content);
  } catch (const InputError& e) {
    fs::remove(tmp, ec);
    fail(path, std::string("cannot write it, ") + e.what());
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(path, "cannot replace the file: " + ec.message());
  }
}

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw InputError("output folder: expected a path, got an empty one");
  if (!dir_.has_filename()) dir_ = dir_.parent_path();  // "out/" -> "out"
  std::error_code ec;
  const fs::path abs = fs::absolute(dir_, ec).lexically_normal();
  if (ec) fail(dir_, "cannot resolve the path: " + ec.message());
  if (fs::exists(abs, ec)) {
    if (!fs::is_directory(abs, ec)) fail(dir_, "expected a folder, got an existing file");
    if (!writableDir(abs)) fail(dir_, "expected a writable folder, got one without write access");
    // Stage next to the folder when allowed there, else inside it (still one file system).
    parent_ = writableDir(abs.parent_path()) ? abs.parent_path() : abs;
    dir_ = abs;
    return;
  }
  fs::path p = abs.parent_path();
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  if (p.empty()) fail(dir_, "cannot find an existing folder above it");
  if (!fs::is_directory(p, ec))
    fail(dir_, "cannot create the folder: " + p.string() + " is a file, not a folder");
  if (!writableDir(p)) fail(dir_, "cannot create the folder: no write access to " + p.string());
  parent_ = p;
  dir_ = abs;
}

OutputDir::~OutputDir() { removeStaging(); }

void OutputDir::checkName(const std::string& name) const {
  const fs::path p(name);
  const bool bad = name.empty() || p.is_absolute() || !p.has_filename() ||
                   std::any_of(p.begin(), p.end(), [](const fs::path& c) {
                     return c == ".." || c == "." || c.empty();
                   });
  if (bad) throw std::invalid_argument("OutputDir: bad file name \"" + name + "\"");
  const auto same = [&](const std::string& n) { return fs::path(n).lexically_normal() == p; };
  if (std::any_of(contents_.begin(), contents_.end(),
                  [&](const auto& c) { return same(c.first); }) ||
      std::any_of(staged_.begin(), staged_.end(), same))
    throw std::invalid_argument("OutputDir: \"" + name + "\" added twice");
  if (committed_) throw std::logic_error("OutputDir: already committed");
}

void OutputDir::add(const std::string& name, std::string content) {
  checkName(name);
  contents_.emplace_back(name, std::move(content));
}

const fs::path& OutputDir::staging() {
  if (!staging_.empty()) return staging_;
  const std::string base = ".hexweb-staging-" + dir_.filename().string() + "-";
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path s = parent_ / (base + uniqueSuffix());
    std::error_code ec;
    if (fs::create_directory(s, ec)) {
      staging_ = s;
      fs::create_directory(s / "new", ec);
      if (!ec) fs::create_directory(s / "old", ec);
      if (ec) fail(dir_, "cannot create the staging folder " + s.string() + ": " + ec.message());
      return staging_;
    }
    if (ec) fail(dir_, "cannot create the staging folder " + s.string() + ": " + ec.message());
  }
  fail(dir_, "cannot create a staging folder in " + parent_.string());
}

fs::path OutputDir::stagePath(const std::string& name) {
  checkName(name);
  const fs::path p = staging() / "new" / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) fail(dir_, "cannot create " + p.parent_path().string() + ": " + ec.message());
  staged_.push_back(name);
  return p;
}

std::vector<std::string> OutputDir::names() const {
  std::vector<std::string> n;
  for (const auto& c : contents_) n.push_back(c.first);
  n.insert(n.end(), staged_.begin(), staged_.end());
  return n;
}

void OutputDir::removeStaging() noexcept {
  if (staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  staging_.clear();
}

void OutputDir::commit() {
  if (committed_) throw std::logic_error("OutputDir: already committed");
  // The staging folder goes whatever happens: after a failure the result is given up.
  struct RemoveStaging {
    OutputDir* self;
    ~RemoveStaging() { self->removeStaging(); }
  } removeStagingAtExit{this};
  // 1. Everything into the staging folder; nothing in dir_ yet.
  const fs::path stage = staging();
  for (const auto& [name, content] : contents_) {
    const fs::path p = stage / "new" / name;
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
    if (ec) fail(dir_, "cannot create " + p.parent_path().string() + ": " + ec.message());
    writeWhole(p, content);
  }
  for (const std::string& name : staged_)
    if (!fs::is_regular_file(stage / "new" / name))
      throw std::runtime_error("OutputDir: the writer of \"" + name + "\" produced no file in " +
                               (stage / "new").string());

  // 2. Move into place, remembering how to undo each step.
  std::vector<fs::path> createdDirs;                // in creation order
  std::vector<std::pair<std::string, bool>> moved;  // name, whether an old file was set aside
  const auto createDirs = [&](const fs::path& d) {
    std::vector<fs::path> missing;
    for (fs::path p = d; !fs::exists(p); p = p.parent_path()) missing.push_back(p);
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      std::error_code ec;
      fs::create_directory(*it, ec);
      if (ec) fail(*it, "cannot create the folder: " + ec.message());
      createdDirs.push_back(*it);
    }
  };
  try {
    createDirs(dir_);
    for (const std::string& name : names()) {
      const fs::path target = dir_ / name;
      const fs::path fresh = stage / "new" / name;
      const fs::path old = stage / "old" / name;
      createDirs(target.parent_path());
      std::error_code ec;
      const auto st = fs::symlink_status(target, ec);
      bool replaced = false;
      if (fs::exists(st)) {
        if (fs::is_directory(st)) fail(target, "expected a file to replace, got a folder");
        fs::create_directories(old.parent_path(), ec);
        fs::rename(target, old, ec);
        if (ec) fail(target, "cannot replace the file: " + ec.message());
        replaced = true;
      }
      fs::rename(fresh, target, ec);
      if (ec) {
        if (replaced) {
          std::error_code ignored;
          fs::rename(old, target, ignored);
        }
        fail(target, "cannot move the file into place: " + ec.message());
      }
      moved.emplace_back(name, replaced);
    }
  } catch (...) {
    // Undo in reverse order: the new files leave, the replaced ones come back.
    std::error_code ec;
    for (auto it = moved.rbegin(); it != moved.rend(); ++it) {
      fs::remove(dir_ / it->first, ec);
      if (it->second) fs::rename(stage / "old" / it->first, dir_ / it->first, ec);
    }
    for (auto it = createdDirs.rbegin(); it != createdDirs.rend(); ++it) fs::remove(*it, ec);
    try {
      throw;
    } catch (const fs::filesystem_error& e) {
      fail(dir_, std::string("cannot write the output: ") + e.what());
    }
  }
  committed_ = true;
}

}  // namespace hexweb::io
