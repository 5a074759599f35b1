// All-or-nothing output folders (ARCHITECTURE.md: "Files are written whole or not at all").
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hexweb::io {

// Writes `content` to `path` through a temporary file in the same folder and a rename, so the
// file is either the old one or the whole new one. Throws io::InputError naming the path.
void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

// Collects the files of one result and puts them into `dir` only at commit(): they are first
// written into a hidden staging folder next to `dir` (same file system, so moving is a
// rename), then moved into place; if anything fails, files already moved are taken back (and
// files they replaced restored), so `dir` is as before. Without commit() nothing is written and
// the destructor removes the staging folder.
//
//   OutputDir out(dir);
//   out.add("web.json", webToJson(web));
//   writeStep(shape, out.stagePath("web.step"));   // writers that need a path
//   out.commit();
class OutputDir {
 public:
  // Checks at once that `dir` is, or can be created as, a writable folder (a long run should
  // not fail only at the end); throws io::InputError naming the path otherwise.
  explicit OutputDir(std::filesystem::path dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // A file of the result, written at commit(). `name` is relative ("web.json",
  // "profiles/rib_001.dxf"), without "..". A name given twice is std::invalid_argument.
  void add(const std::string& name, std::string content);
  // Where a writer should write the file `name` now (inside the staging folder, whose
  // subfolders exist). The file must exist at commit().
  std::filesystem::path stagePath(const std::string& name);
  // Moves everything into `dir` (created if needed). Throws io::InputError naming the path on
  // failure, after undoing what it had done; the staging folder (with any stagePath() files) is
  // gone either way. Call at most once.
  void commit();

  const std::filesystem::path& dir() const { return dir_; }
  // Names added or staged so far, in order.
  std::vector<std::string> names() const;

 private:
  void checkName(const std::string& name) const;
  const std::filesystem::path& staging();
  void removeStaging() noexcept;

  std::filesystem::path dir_;
  std::filesystem::path parent_;   // nearest existing ancestor of dir_ (the staging lives there)
  std::filesystem::path staging_;  // empty until needed
  std::vector<std::pair<std::string, std::string>> contents_;  // add()
  std::vector<std::string> staged_;                            // stagePath()
  bool committed_ = false;
};

}  // namespace hexweb::io
