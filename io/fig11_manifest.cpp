#include "io/fig11_manifest.h"

#include <algorithm>
#include <limits>

#include "io/json_reader.h"

namespace hexweb::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "hexweb-fig11/1";

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    parts.push_back(
        trim(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

// "paper": vertices, seconds and the relative figures (>= 0).
void readPaper(const JsonNode& node, Fig11Row& row) {
  node.requireObject({"vertices", "seconds", "max_kappa_g", "planarity", "circularity",
                      "fairness_ii", "fairness_iii", "boundary", "proximity"});
  if (const auto v = node.find("vertices"))
    row.vertices = v->toInt(1, std::numeric_limits<int>::max(), "a vertex count >= 1");
  if (const auto s = node.find("seconds")) row.seconds = s->toPositive();
  for (const std::string& name : fig11Figures())
    if (const auto f = node.find(name)) {
      const double d = f->toFinite();
      if (d < 0) f->failValue("a relative figure >= 0");
      row.figures[name] = d;
    }
}

void readWeights(const JsonNode& node, Fig11Row& row) {
  node.requireObject({"max_kappa_g", "planarity", "circularity", "fairness_ii", "fairness_iii",
                      "boundary", "proximity"});
  for (const std::string& name : fig11Figures())
    if (const auto w = node.find(name)) row.weights[name] = w->toPositive();
}

}  // namespace

const std::vector<std::string>& fig11Figures() {
  static const std::vector<std::string> names = {"max_kappa_g", "planarity",    "circularity",
                                                 "fairness_ii", "fairness_iii", "boundary",
                                                 "proximity"};
  return names;
}

std::vector<std::string> Fig11Row::figureNumbers() const { return splitComma(figure); }

Fig11Manifest parseFig11Manifest(const std::string& text, const fs::path& file) {
  const std::string name = file.string();
  const Json doc = parseJsonText(text, name);
  const JsonNode root(doc, name);
  root.requireFormat(kFormat);
  root.requireObject({"format", "description", "rows"});
  Fig11Manifest m;
  m.file = name;
  if (const auto d = root.find("description")) m.description = d->toString();
  const JsonNode rows = root.get("rows", "an array of rows");
  rows.requireArray(1, "an array of at least one row");
  const fs::path base = fs::absolute(file).lexically_normal().parent_path();
  for (size_t k = 0; k < rows.size(); ++k) {
    const JsonNode r = rows[k];
    r.requireObject({"figure", "job", "what", "paper", "paper_weights"});
    Fig11Row row;
    const JsonNode fig = r.get("figure", "the paper's figure number(s), e.g. \"4, 6\"");
    row.figure = fig.toNonEmptyString();
    for (const std::string& n : row.figureNumbers())
      if (n.empty()) fig.failValue("figure numbers separated by commas, e.g. \"4, 6\"");
    row.jobText = r.get("job", "a job file (relative to the manifest)").toNonEmptyString();
    const fs::path rel(row.jobText);
    row.job = (rel.is_absolute() ? rel : base / rel).lexically_normal();
    if (const auto w = r.find("what")) row.what = w->toString();
    readPaper(r.get("paper", "the paper's figures (an object)"), row);
    if (const auto w = r.find("paper_weights")) readWeights(*w, row);
    m.rows.push_back(std::move(row));
  }
  return m;
}

Fig11Manifest readFig11Manifest(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError(file.string() + ": expected a Fig. 11 manifest (" + kFormat +
                     "), got no such file");
  return parseFig11Manifest(readTextFile(file, std::string("a Fig. 11 manifest (") + kFormat + ")"),
                            file);
}

std::vector<size_t> selectFig11Rows(const Fig11Manifest& m, const std::string& spec) {
  std::vector<size_t> all(m.rows.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = k;
  if (spec.empty()) return all;
  std::vector<std::string> known;
  for (const Fig11Row& r : m.rows)
    for (const std::string& n : r.figureNumbers()) known.push_back(n);
  std::vector<bool> chosen(m.rows.size(), false);
  for (const std::string& item : splitComma(spec)) {
    if (item.empty())
      throw InputError("--rows: expected figure numbers separated by commas (e.g. 1,7), got \"" +
                       spec + "\"");
    bool found = false;
    for (size_t k = 0; k < m.rows.size(); ++k) {
      const auto nums = m.rows[k].figureNumbers();
      if (std::find(nums.begin(), nums.end(), item) != nums.end()) chosen[k] = found = true;
    }
    if (!found)
      throw InputError("--rows: expected figure numbers of rows of " + m.file + " (" +
                       listChoices(known, false) + "), got \"" + item + "\"");
  }
  std::vector<size_t> out;
  for (size_t k = 0; k < chosen.size(); ++k)
    if (chosen[k]) out.push_back(k);
  return out;
}

}  // namespace hexweb::io
