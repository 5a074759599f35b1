#include "io/sweep.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "io/json_reader.h"

namespace hexweb::io {

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;

namespace {

// More variants than anyone can look at in a table; catches a grid typed with a stray zero.
constexpr size_t kMaxVariants = 100000;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

// JSON types as a user sees them: integers and reals are both numbers.
std::string typeName(const OJson& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "true or false";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

bool sameType(const OJson& a, const OJson& b) {
  return (a.is_number() && b.is_number()) || a.type() == b.type();
}

std::string shortDump(const OJson& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string inQuotes(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

std::vector<JsonPathStep> parseJsonPath(const std::string& path, const std::string& where) {
  std::vector<JsonPathStep> steps;
  size_t i = 0;
  const auto bad = [&](const std::string& why) {
    fail(where, "bad JSON path " + inQuotes(path) + " (" + why +
                    "; write it like lattice.vertices or properties[2].every)");
  };
  if (path.empty()) bad("empty");
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos) bad("no ] after [");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 6 ||
          !std::all_of(digits.begin(), digits.end(),
                       [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }))
        bad("an index must be a number");
      if (steps.empty()) bad("an index needs a key before it");
      JsonPathStep s;
      s.index = std::stoi(digits);
      steps.push_back(s);
      i = close + 1;
      if (i < path.size() && path[i] != '.' && path[i] != '[') bad("expected . or [ after ]");
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad("ends with .");
      }
      continue;
    }
    size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') {
      const char c = path[end];
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
        bad(std::string("unexpected character '") + c + "'");
      ++end;
    }
    if (end == i) bad("empty key");
    JsonPathStep s;
    s.key = path.substr(i, end - i);
    steps.push_back(s);
    i = end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) bad("ends with .");
    }
  }
  return steps;
}

bool setJsonPath(OJson& doc, const std::string& path, const OJson& value,
                 const std::string& where) {
  const std::vector<JsonPathStep> steps = parseJsonPath(path, where);
  OJson* node = &doc;
  std::string walked;
  for (size_t s = 0; s < steps.size(); ++s) {
    const JsonPathStep& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step.index >= 0) {
      if (!node->is_array())
        fail(where, inQuotes(walked) + " is " + typeName(*node) +
                        " in the base job, not an array, so " + inQuotes(path) + " does not exist");
      if (static_cast<size_t>(step.index) >= node->size())
        fail(where, inQuotes(path) + " is not in the base job: " + walked + " has " +
                        std::to_string(node->size()) + " element" + (node->size() == 1 ? "" : "s") +
                        " (indices from 0)");
      walked += "[" + std::to_string(step.index) + "]";
      node = &(*node)[static_cast<size_t>(step.index)];
    } else {
      if (!node->is_object())
        fail(where, inQuotes(walked) + " is " + typeName(*node) +
                        " in the base job, not an object, so " + inQuotes(path) +
                        " does not exist");
      walked += (walked.empty() ? "" : ".") + step.key;
      const auto it = node->find(step.key);
      if (it == node->end()) {
        if (!last)
          fail(where, inQuotes(path) + " is not in the base job (it has no " + inQuotes(walked) +
                          "; add it to the base job first)");
        (*node)[step.key] = value;  // new key: the job parser judges it
        return false;
      }
      node = &*it;
    }
  }
  if (!sameType(*node, value))
    fail(where, "expected " + typeName(*node) + " like the base job's " + path + " (" +
                    shortDump(*node) + "), got " + shortDump(value));
  *node = value;
  return true;
}

std::string variantId(int index, int count) {
  int width = 4;
  for (int c = count - 1; c >= 10000; c /= 10) ++width;
  char buf[32];
  std::snprintf(buf, sizeof buf, "v%0*d", width, index);
  return buf;
}

Sweep parseSweep(const std::string& text, const fs::path& file) {
  const std::string name = file.string();
  // parseJsonText gives line/column messages and rejects repeated keys; the ordered copy keeps
  // the grid in the order it was written (first key varies slowest).
  const Json checked = parseJsonText(text, name);
  const JsonNode root(checked, name);
  root.requireObject({"format", "description", "base", "grid", "variants"});
  const std::string format = root.get("format", "\"hexweb-sweep/1\"").toString();
  if (format != "hexweb-sweep/1") root.get("format", "").failValue("\"hexweb-sweep/1\"");
  const OJson doc = OJson::parse(text);

  Sweep sweep;
  sweep.file = fs::absolute(file).lexically_normal();
  const JsonNode baseNode = root.get("base", "the base job file (relative to the sweep file)");
  const fs::path baseRel(baseNode.toNonEmptyString());
  sweep.baseJob =
      (baseRel.is_relative() ? sweep.file.parent_path() / baseRel : baseRel).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(sweep.baseJob, ec))
    baseNode.fail("an existing job file",
                  baseNode.json().dump() + " (" + sweep.baseJob.string() + ": no such file)");
  // The base job must be valid on its own; its messages name the base file.
  const std::string baseText = readTextFile(sweep.baseJob, "a readable job file");
  const JobSpec baseSpec = parseJob(baseText, sweep.baseJob);
  const OJson baseDoc = OJson::parse(baseText);

  const auto grid = root.find("grid");
  const auto listed = root.find("variants");
  if (!grid && !listed)
    root.failMissing("grid", "a grid {\"json.path\": [values]} and/or variants [{...}]");

  // The raw variants: a list of (path, value) in sweep order, plus where they came from.
  struct Raw {
    std::vector<std::pair<std::string, OJson>> edits;
    std::vector<std::string> where;  // per edit, for messages
  };
  std::vector<Raw> raws;
  const auto addParameter = [&](const std::string& p) {
    if (std::find(sweep.parameters.begin(), sweep.parameters.end(), p) == sweep.parameters.end())
      sweep.parameters.push_back(p);
  };

  if (grid) {
    if (!grid->json().is_object()) grid->failValue("an object {\"json.path\": [values]}");
    if (grid->json().empty())
      grid->failValue("at least one {\"json.path\": [values]} (the grid is empty)");
    const OJson& g = doc.at("grid");
    std::vector<std::pair<std::string, const OJson*>> axes;
    size_t count = 1;
    for (auto it = g.begin(); it != g.end(); ++it) {
      const std::string where = name + ": grid." + inQuotes(it.key());
      parseJsonPath(it.key(), where);
      if (!it.value().is_array() || it.value().empty())
        fail(where, "expected a non-empty array of values, got " + shortDump(it.value()));
      count *= it.value().size();
      if (count > kMaxVariants)
        fail(name + ": grid", "more than " + std::to_string(kMaxVariants) + " variants");
      axes.emplace_back(it.key(), &it.value());
      addParameter(it.key());
    }
    for (size_t k = 0; k < count; ++k) {
      Raw raw;
      size_t rest = k;
      // Last axis fastest: variant k's digits in the mixed radix of the axis sizes.
      std::vector<size_t> digit(axes.size());
      for (size_t a = axes.size(); a-- > 0;) {
        digit[a] = rest % axes[a].second->size();
        rest /= axes[a].second->size();
      }
      for (size_t a = 0; a < axes.size(); ++a) {
        raw.edits.emplace_back(axes[a].first, (*axes[a].second)[digit[a]]);
        raw.where.push_back(name + ": grid." + inQuotes(axes[a].first) + "[" +
                            std::to_string(digit[a]) + "]");
      }
      raws.push_back(std::move(raw));
    }
  }
  if (listed) {
    if (!listed->json().is_array()) listed->failValue("an array of {\"json.path\": value}");
    if (listed->json().empty())
      listed->failValue("at least one variant {\"json.path\": value} (the list is empty)");
    const OJson& vs = doc.at("variants");
    for (size_t k = 0; k < vs.size(); ++k) {
      const std::string vwhere = name + ": variants[" + std::to_string(k) + "]";
      if (!vs[k].is_object())
        fail(vwhere, "expected an object {\"json.path\": value}, got " + shortDump(vs[k]));
      Raw raw;
      for (auto it = vs[k].begin(); it != vs[k].end(); ++it) {
        raw.edits.emplace_back(it.key(), it.value());
        raw.where.push_back(vwhere + "." + inQuotes(it.key()));
        addParameter(it.key());
      }
      raws.push_back(std::move(raw));
    }
  }
  if (raws.size() > kMaxVariants)
    fail(name, "more than " + std::to_string(kMaxVariants) + " variants");

  const int count = static_cast<int>(raws.size());
  for (int k = 0; k < count; ++k) {
    const Raw& raw = raws[static_cast<size_t>(k)];
    SweepVariant v;
    v.index = k;
    v.id = variantId(k, count);
    OJson job = baseDoc;
    std::vector<bool> existed;
    for (size_t e = 0; e < raw.edits.size(); ++e)
      existed.push_back(setJsonPath(job, raw.edits[e].first, raw.edits[e].second, raw.where[e]));
    try {
      v.job = parseJob(job.dump(), sweep.baseJob);
    } catch (const InputError& err) {
      std::string edits;
      for (size_t e = 0; e < raw.edits.size(); ++e) {
        edits += (e ? ", " : "") + raw.edits[e].first + " = " + shortDump(raw.edits[e].second);
        if (!existed[e]) edits += " (not in the base job)";
      }
      fail(name + ": variant " + v.id + " (" + edits + ")",
           "the job it makes is invalid: " + std::string(err.what()));
    }
    // Absolute paths so that the job runs from the variant's folder; the parser has resolved
    // them against the base job's folder.
    if (job.contains("reference") && job["reference"].is_object()) {
      OJson& ref = job["reference"];
      if (ref.contains("surface") && !v.job.reference.surface.empty())
        ref["surface"] = v.job.reference.surface.string();
      if (ref.contains("boundary") && !v.job.reference.boundaryFile.empty())
        ref["boundary"] = v.job.reference.boundaryFile.string();
    }
    if (job.contains("init") && job["init"].is_object() && job["init"].contains("file") &&
        !v.job.init.file.empty())
      job["init"]["file"] = v.job.init.file.string();
    job["name"] = baseSpec.name + "-" + v.id;
    v.jobText = job.dump(2) + "\n";
    for (const std::string& p : sweep.parameters)
      for (const auto& [path, value] : raw.edits)
        if (path == p) v.edits.push_back({path, value});
    sweep.variants.push_back(std::move(v));
  }
  return sweep;
}

Sweep readSweep(const fs::path& file) {
  return parseSweep(readTextFile(file, "a readable sweep file (hexweb-sweep/1)"), file);
}

}  // namespace hexweb::io
