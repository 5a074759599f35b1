// io/sweep.h: JSON paths, edits against the base job, grid order, ids and the variant jobs.
#include "io/sweep.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace {

namespace fs = std::filesystem;
using hexweb::io::InputError;
using OJson = nlohmann::ordered_json;

const fs::path kData = fs::path(HEXWEB_SOURCE_DIR) / "tests/apps/variants/data";

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepPath, ParsesKeysAndIndices) {
  const auto s = hexweb::io::parseJsonPath("fairing[0].family[2]", "x");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].key, "fairing");
  EXPECT_EQ(s[1].index, 0);
  EXPECT_EQ(s[2].key, "family");
  EXPECT_EQ(s[3].index, 2);
  for (const char* bad : {"", ".a", "a.", "a..b", "[0]", "a[x]", "a[1", "a[0]b", "a b"})
    EXPECT_NE(messageOf([&] {
                hexweb::io::parseJsonPath(bad, "sweep.json: grid");
              }).find("sweep.json: grid: bad JSON path"),
              std::string::npos)
        << bad;
}

TEST(SweepPath, SetKeepsTypesAndNeedsExistingParents) {
  OJson doc = OJson::parse(R"({"lattice": {"vertices": 400}, "properties": [{"family": 1}],
                               "name": "a"})");
  EXPECT_TRUE(hexweb::io::setJsonPath(doc, "lattice.vertices", 2.5, "w"));
  EXPECT_EQ(doc["lattice"]["vertices"], 2.5);  // numbers are one type; the job parser judges
  EXPECT_FALSE(hexweb::io::setJsonPath(doc, "properties[0].every", 3, "w"));
  EXPECT_EQ(doc["properties"][0]["every"], 3);
  EXPECT_NE(messageOf([&] {
              hexweb::io::setJsonPath(doc, "name", 3, "w");
            }).find("w: expected a string like the base job's name (\"a\"), got 3"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              hexweb::io::setJsonPath(doc, "properties[1].every", 3, "w");
            }).find("properties has 1 element"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              hexweb::io::setJsonPath(doc, "solver.max_iterations", 3, "w");
            }).find("not in the base job"),
            std::string::npos);
  EXPECT_NE(
      messageOf([&] { hexweb::io::setJsonPath(doc, "lattice[0]", 3, "w"); }).find("not an array"),
      std::string::npos);
}

TEST(Sweep, GridFirstKeySlowestThenVariantsWithAbsolutePaths) {
  const std::string text = R"({"format": "hexweb-sweep/1", "base": "saddle_job.json",
    "grid": {"properties[2].every": [1, 2], "lattice.vertices": [300, 350, 400]},
    "variants": [{"fairing[0].weight": 0.1}]})";
  const hexweb::io::Sweep s = hexweb::io::parseSweep(text, kData / "sweep.json");
  ASSERT_EQ(s.variants.size(), 7u);
  EXPECT_EQ(s.baseJob, kData / "saddle_job.json");
  ASSERT_EQ(s.parameters.size(), 3u);
  EXPECT_EQ(s.parameters[0], "properties[2].every");  // file order, not alphabetical
  EXPECT_EQ(s.parameters[2], "fairing[0].weight");
  EXPECT_EQ(s.variants[4].id, "v0004");
  EXPECT_EQ(s.variants[4].job.properties[2].every, 2);
  EXPECT_EQ(s.variants[4].job.lattice.vertices, 350);
  EXPECT_EQ(s.variants[6].job.fairing[0].weight, 0.1);
  EXPECT_EQ(s.variants[6].job.lattice.vertices, 400);  // the base job's
  ASSERT_EQ(s.variants[6].edits.size(), 1u);
  const OJson job = OJson::parse(s.variants[6].jobText);
  EXPECT_EQ(job["reference"]["surface"], (kData / "saddle.obj").string());
  EXPECT_EQ(job["name"], "saddle-small-v0006");
  EXPECT_EQ(hexweb::io::variantId(3, 20000), "v00003");
}

}  // namespace
