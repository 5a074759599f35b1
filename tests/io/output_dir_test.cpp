#include "io/output_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "io/job.h"
#include "tests/io/temp_dir.h"

namespace hexweb::io {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;
using testing::readFile;
using testing::TempDir;

// Everything under `dir`, relative, sorted (hidden files included).
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

using Names = std::vector<std::string>;

TEST(OutputDir, CommitMovesAllFilesIntoANewFolder) {
  TempDir tmp;
  const fs::path dir = tmp / "run/out";  // two levels that do not exist yet
  {
    OutputDir out(dir);
    out.add("web.json", "{}\n");
    out.add("profiles/rib_001.txt", "rib");
    const fs::path staged = out.stagePath("web.step");
    std::ofstream(staged) << "ISO-10303-21;";
    EXPECT_FALSE(fs::exists(tmp / "run")) << "nothing may appear before commit";
    EXPECT_EQ(out.names(), (Names{"web.json", "profiles/rib_001.txt", "web.step"}));
    out.commit();
  }
  EXPECT_EQ(listing(tmp.path()),
            (Names{"run", "run/out", "run/out/profiles", "run/out/profiles/rib_001.txt",
                   "run/out/web.json", "run/out/web.step"}));
  EXPECT_EQ(readFile(dir / "web.json"), "{}\n");
  EXPECT_EQ(readFile(dir / "profiles/rib_001.txt"), "rib");
  EXPECT_EQ(readFile(dir / "web.step"), "ISO-10303-21;");
}

TEST(OutputDir, WithoutCommitNothingIsLeft) {
  TempDir tmp;
  {
    OutputDir out(tmp / "out");
    out.add("a.txt", "a");
    std::ofstream(out.stagePath("b.txt")) << "b";
    EXPECT_FALSE(listing(tmp.path()).empty());  // the staging folder
  }
  EXPECT_TRUE(listing(tmp.path()).empty());
}

TEST(OutputDir, CommitReplacesFilesAndKeepsOthers) {
  TempDir tmp;
  tmp.write("out/web.json", "old");
  tmp.write("out/notes.txt", "mine");
  OutputDir out(tmp / "out");
  out.add("web.json", "new");
  out.commit();
  EXPECT_EQ(listing(tmp.path()), (Names{"out", "out/notes.txt", "out/web.json"}));
  EXPECT_EQ(readFile(tmp / "out/web.json"), "new");
  EXPECT_EQ(readFile(tmp / "out/notes.txt"), "mine");
}

// A failure in the middle of moving files into place undoes the moves already done.
TEST(OutputDir, FailedCommitLeavesTheFolderAsItWas) {
  TempDir tmp;
  tmp.write("out/a.txt", "old a");
  fs::create_directories(tmp / "out/c.txt");  // a folder where a file should go
  OutputDir out(tmp / "out");
  out.add("a.txt", "new a");
  out.add("b.txt", "new b");
  out.add("c.txt", "new c");
  try {
    out.commit();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.txt: expected a file to replace, got a folder"));
  }
  EXPECT_EQ(listing(tmp.path()), (Names{"out", "out/a.txt", "out/c.txt"}));
  EXPECT_EQ(readFile(tmp / "out/a.txt"), "old a");
}

TEST(OutputDir, FailedCommitOfANewFolderLeavesNothing) {
  TempDir tmp;
  OutputDir out(tmp / "new/out");
  out.add("a.txt", "a");
  out.stagePath("never-written.step");
  EXPECT_THROW(out.commit(), std::runtime_error);
  EXPECT_TRUE(listing(tmp.path()).empty());
}

TEST(OutputDir, UnwritableDestinationIsAnInputErrorAndLeavesNothing) {
  TempDir tmp;
  tmp.write("file.txt", "x");
  // Below a regular file no folder can be made (chmod would not stop root, which runs CI).
  try {
    OutputDir out(tmp / "file.txt/out");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("file.txt/out: cannot create the folder"));
    EXPECT_THAT(e.what(), HasSubstr("file.txt is a file"));
  }
  try {
    OutputDir out(tmp / "file.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("file.txt: expected a folder, got an existing file"));
  }
  EXPECT_EQ(listing(tmp.path()), (Names{"file.txt"}));
  EXPECT_EQ(readFile(tmp / "file.txt"), "x");
}

TEST(OutputDir, BadNamesAreProgrammingErrors) {
  TempDir tmp;
  OutputDir out(tmp / "out");
  out.add("a.txt", "");
  EXPECT_THROW(out.add("a.txt", ""), std::invalid_argument);
  EXPECT_THROW(out.stagePath("a.txt"), std::invalid_argument);
  EXPECT_THROW(out.add("../escape.txt", ""), std::invalid_argument);
  EXPECT_THROW(out.add("/abs.txt", ""), std::invalid_argument);
  EXPECT_THROW(out.add("", ""), std::invalid_argument);
  out.commit();
  EXPECT_THROW(out.commit(), std::logic_error);
  EXPECT_EQ(listing(tmp.path()), (Names{"out", "out/a.txt"}));
}

TEST(WriteFileAtomic, WritesReplacesAndLeavesNoTemporary) {
  TempDir tmp;
  writeFileAtomic(tmp / "a.txt", "one");
  EXPECT_EQ(readFile(tmp / "a.txt"), "one");
  writeFileAtomic(tmp / "a.txt", std::string(100000, 'x'));
  EXPECT_EQ(readFile(tmp / "a.txt"), std::string(100000, 'x'));
  EXPECT_EQ(listing(tmp.path()), (Names{"a.txt"}));
  try {
    writeFileAtomic(tmp / "missing/a.txt", "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing/a.txt: cannot write it"));
  }
  EXPECT_THROW(writeFileAtomic(tmp.path(), "x"), InputError);
  EXPECT_EQ(listing(tmp.path()), (Names{"a.txt"}));
}

}  // namespace
}  // namespace hexweb::io
