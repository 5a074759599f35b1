// Checked reading of user JSON files (job, web, ...): every failure throws io::InputError with
// the message "FILE: json.path: expected WHAT, got WHAT" (ARCHITECTURE.md, File contracts).
#pragma once

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/job.h"

namespace hexweb::io {

using Json = nlohmann::json;

// Whole content of a file; InputError "FILE: expected <what>, got ..." when it cannot be read.
std::string readTextFile(const std::filesystem::path& file, const std::string& what);

// Length units a job or web file may declare.
const std::vector<std::string>& knownUnits();
// Polyline properties of job and web files: geodesic, planar, horizontal, vertical, circular.
const std::vector<std::string>& polylineProperties();

// Parses strict JSON (no comments); a syntax error names line and column, a key repeated in
// one object is an error too (nlohmann would silently keep the last one).
Json parseJsonText(const std::string& text, const std::string& fileForMessages);

// Short rendering of a value for "got ...": 4, "abc", true, null, [1,2], an object.
std::string describeJson(const Json& value);

// "a", "b" or "c" (each quoted when `quote`).
std::string listChoices(const std::vector<std::string>& choices, bool quote = true);

// A value inside a parsed file together with where it is, for messages. Holds a reference to
// the value: the parsed document must outlive it.
class JsonNode {
 public:
  JsonNode(const Json& value, std::string file, std::string path = "");

  const Json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  // JSON path, e.g. "properties[1].family"; empty at the top level.
  const std::string& path() const { return path_; }
  // Path of a child key / element (for messages about values that are absent).
  std::string childPath(const std::string& key) const;
  std::string elementPath(size_t index) const;

  // "FILE: PATH: expected EXPECTED, got GOT".
  [[noreturn]] void fail(const std::string& expected, const std::string& got) const;
  // Same with got = this value.
  [[noreturn]] void failValue(const std::string& expected) const;
  // A required key is absent.
  [[noreturn]] void failMissing(const std::string& key, const std::string& expected) const;
  // A document's root: an object whose "format" is `format`, checked before its other keys so
  // that a file of another kind passed by mistake says so instead of listing unknown keys.
  void requireFormat(const std::string& format) const;

  // Objects. `requireObject` also rejects keys outside `allowed` (with a "did you mean").
  void requireObject(std::initializer_list<const char*> allowed) const;
  bool has(const std::string& key) const;
  std::optional<JsonNode> find(const std::string& key) const;
  JsonNode get(const std::string& key, const std::string& expectedIfMissing) const;

  // Arrays.
  void requireArray(size_t minSize = 0, const std::string& expected = "") const;
  size_t size() const { return value_->size(); }
  JsonNode operator[](size_t index) const;

  // Scalars.
  bool toBool() const;
  std::string toString() const;  // any string
  std::string toNonEmptyString() const;
  // One of `choices` ("did you mean" on a near miss).
  std::string toChoice(const std::vector<std::string>& choices) const;
  // An integer (not 2.0) in [lo, hi]; `expected` replaces the default wording.
  int toInt(long long lo, long long hi, const std::string& expected = "") const;
  double toFinite() const;    // any finite number
  double toPositive() const;  // finite and > 0

 private:
  const Json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace hexweb::io
