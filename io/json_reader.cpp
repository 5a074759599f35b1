#include "io/json_reader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace hexweb::io {

namespace {

constexpr size_t kMaxShown = 40;  // longer values are summarised in messages

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean "x"?)" when a choice is within a third of the word's length.
std::string suggestion(const std::string& word, const std::vector<std::string>& choices) {
  size_t best = std::numeric_limits<size_t>::max();
  std::string bestChoice;
  for (const std::string& c : choices) {
    const size_t d = editDistance(word, c);
    if (d < best) best = d, bestChoice = c;
  }
  if (bestChoice.empty() || best == 0 || best > std::max<size_t>(1, word.size() / 3)) return "";
  return " (did you mean \"" + bestChoice + "\"?)";
}

std::string joinPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Position of the parser inside nested containers, to name the path of a duplicate key.
struct Frame {
  bool object = false;
  std::string key;   // current key (objects)
  size_t index = 0;  // current element (arrays)
  std::set<std::string> keys;
};

std::string framesPath(const std::vector<Frame>& frames, size_t count) {
  std::string p;
  for (size_t k = 0; k < count; ++k) {
    if (frames[k].object)
      p = joinPath(p, frames[k].key);
    else
      p += "[" + std::to_string(frames[k].index) + "]";
  }
  return p;
}

}  // namespace

std::string readTextFile(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string() + ": expected " + what + ", got a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(file.string() + ": expected " + what + ", got " +
                     (std::filesystem::exists(file, ec) ? std::string(std::strerror(errno))
                                                        : std::string("no such file")));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string() + ": expected " + what + ", got a read error");
  return text.str();
}

const std::vector<std::string>& knownUnits() {
  static const std::vector<std::string> units = {"m", "cm", "mm", "in", "ft"};
  return units;
}

const std::vector<std::string>& polylineProperties() {
  static const std::vector<std::string> names = {"geodesic", "planar",   "horizontal",
                                                 "vertical", "circular", "congruent"};
  return names;
}

std::string listChoices(const std::vector<std::string>& choices, bool quote) {
  std::string s;
  for (size_t k = 0; k < choices.size(); ++k) {
    if (k > 0) s += k + 1 == choices.size() ? " or " : ", ";
    s += quote ? "\"" + choices[k] + "\"" : choices[k];
  }
  return s;
}

Json parseJsonText(const std::string& text, const std::string& file) {
  std::vector<Frame> frames;
  const auto track = [&](int, Json::parse_event_t event, Json& parsed) -> bool {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames.push_back(Frame{event == E::object_start, "", 0, {}});
        break;
      case E::key: {
        Frame& f = frames.back();
        const std::string key = parsed.get<std::string>();
        f.key = key;
        if (!f.keys.insert(key).second)
          throw InputError(file + ": " + framesPath(frames, frames.size()) +
                           ": expected each key once per object, got \"" + key + "\" again");
        break;
      }
      case E::object_end:
      case E::array_end:
        frames.pop_back();
        if (!frames.empty() && !frames.back().object) ++frames.back().index;
        break;
      case E::value:
        if (!frames.empty() && !frames.back().object) ++frames.back().index;
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, track);
  } catch (const Json::exception& e) {
    // what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..." (or
    // out_of_range.406 for a number that overflows a double).
    std::string what = e.what();
    const size_t close = what.find("] ");
    if (close != std::string::npos) what = what.substr(close + 2);
    throw InputError(file + ": expected valid JSON, got " + what);
  }
}

std::string describeJson(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return v.empty() ? "an empty object" : "an object";
    case Json::value_t::number_float:
      if (!std::isfinite(v.get<double>())) return "a number too large for a double";
      return v.dump();
    case Json::value_t::array: {
      const std::string s = v.dump();
      if (s.size() <= kMaxShown) return s;
      return "an array of " + std::to_string(v.size()) + " elements";
    }
    case Json::value_t::string: {
      const std::string s = v.dump();
      if (s.size() <= kMaxShown) return s;
      return s.substr(0, kMaxShown - 4) + "...\"";
    }
    default:
      return v.dump();
  }
}

JsonNode::JsonNode(const Json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

std::string JsonNode::childPath(const std::string& key) const { return joinPath(path_, key); }

std::string JsonNode::elementPath(size_t index) const {
  return path_ + "[" + std::to_string(index) + "]";
}

void JsonNode::fail(const std::string& expected, const std::string& got) const {
  throw InputError(file_ + ": " + (path_.empty() ? "" : path_ + ": ") + "expected " + expected +
                   ", got " + got);
}

void JsonNode::requireFormat(const std::string& format) const {
  if (!json().is_object()) failValue("a JSON object with \"format\": \"" + format + "\"");
  get("format", "\"" + format + "\"").toChoice({format});
}

void JsonNode::failValue(const std::string& expected) const {
  fail(expected, describeJson(*value_));
}

void JsonNode::failMissing(const std::string& key, const std::string& expected) const {
  JsonNode(*value_, file_, childPath(key)).fail(expected, "nothing (the key is missing)");
}

void JsonNode::requireObject(std::initializer_list<const char*> allowed) const {
  if (!value_->is_object()) failValue("an object");
  const std::vector<std::string> keys(allowed.begin(), allowed.end());
  for (const auto& item : value_->items()) {
    if (std::find(keys.begin(), keys.end(), item.key()) != keys.end()) continue;
    JsonNode(item.value(), file_, childPath(item.key()))
        .fail("one of the keys " + listChoices(keys, false),
              "unknown key \"" + item.key() + "\"" + suggestion(item.key(), keys));
  }
}

bool JsonNode::has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

std::optional<JsonNode> JsonNode::find(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return JsonNode((*value_)[key], file_, childPath(key));
}

JsonNode JsonNode::get(const std::string& key, const std::string& expectedIfMissing) const {
  if (!has(key)) failMissing(key, expectedIfMissing);
  return JsonNode((*value_)[key], file_, childPath(key));
}

void JsonNode::requireArray(size_t minSize, const std::string& expected) const {
  const std::string what = !expected.empty() ? expected
                           : minSize == 0
                               ? "an array"
                               : "an array of at least " + std::to_string(minSize) + " elements";
  if (!value_->is_array() || value_->size() < minSize) failValue(what);
}

JsonNode JsonNode::operator[](size_t index) const {
  return JsonNode((*value_)[index], file_, elementPath(index));
}

bool JsonNode::toBool() const {
  if (!value_->is_boolean()) failValue("true or false");
  return value_->get<bool>();
}

std::string JsonNode::toString() const {
  if (!value_->is_string()) failValue("a string");
  return value_->get<std::string>();
}

std::string JsonNode::toNonEmptyString() const {
  std::string s = toString();
  if (s.empty()) failValue("a non-empty string");
  return s;
}

std::string JsonNode::toChoice(const std::vector<std::string>& choices) const {
  const std::string expected = (choices.size() == 1 ? "" : "one of ") + listChoices(choices);
  if (!value_->is_string()) failValue(expected);
  const std::string s = value_->get<std::string>();
  if (std::find(choices.begin(), choices.end(), s) == choices.end())
    fail(expected, describeJson(*value_) + suggestion(s, choices));
  return s;
}

int JsonNode::toInt(long long lo, long long hi, const std::string& expected) const {
  lo = std::max<long long>(lo, std::numeric_limits<int>::min());
  hi = std::min<long long>(hi, std::numeric_limits<int>::max());
  std::string what = expected;
  if (what.empty()) {
    if (hi == std::numeric_limits<int>::max())
      what = "an integer >= " + std::to_string(lo);
    else
      what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<unsigned long long>();
    if (u > static_cast<unsigned long long>(hi)) failValue(what);
    const auto v = static_cast<long long>(u);
    if (v < lo) failValue(what);
    return static_cast<int>(v);
  }
  if (!value_->is_number_integer()) failValue(what);
  const auto v = value_->get<long long>();
  if (v < lo || v > hi) failValue(what);
  return static_cast<int>(v);
}

double JsonNode::toFinite() const {
  if (!value_->is_number()) failValue("a finite number");
  const double d = value_->get<double>();
  if (!std::isfinite(d)) failValue("a finite number");
  return d;
}

double JsonNode::toPositive() const {
  if (!value_->is_number()) failValue("a finite number > 0");
  const double d = value_->get<double>();
  if (!std::isfinite(d) || !(d > 0)) failValue("a finite number > 0");
  return d;
}

}  // namespace hexweb::io
