#include "io/cad/export_options.h"

#include <cmath>
#include <stdexcept>

#include "io/json_reader.h"
#include "kernel/lattice/lattice.h"

namespace hexweb::io::cad {

namespace {

constexpr int kMaxIndex = 100'000'000;

// A finite number > 0 ("expected > 0, got -1").
double positive(const JsonNode& node) {
  if (!node.json().is_number()) node.failValue("a number > 0");
  const double d = node.json().get<double>();
  if (!std::isfinite(d) || !(d > 0)) node.failValue("> 0");
  return d;
}

double nonNegative(const JsonNode& node) {
  if (!node.json().is_number()) node.failValue("a number >= 0");
  const double d = node.json().get<double>();
  if (!std::isfinite(d) || d < 0) node.failValue(">= 0");
  return d;
}

TriHexOptions readTriHex(const JsonNode& node) {
  TriHexOptions t;
  if (node.json().is_boolean()) return t;  // caller handles false
  if (!node.json().is_object())
    node.failValue("true, false or an object {every, offsets} or {keep}");
  node.requireObject({"every", "offsets", "keep"});
  if (const auto keep = node.find("keep")) {
    if (node.has("every") || node.has("offsets"))
      node.fail("either a rule {every, offsets} or a list {keep}", "both");
    keep->requireObject({"1", "2", "3"});
    std::array<std::vector<int>, 3> lists;
    for (int r = 1; r <= 3; ++r)
      if (const auto list = keep->find(std::to_string(r))) {
        list->requireArray(0, "an array of polyline indices");
        for (size_t k = 0; k < list->size(); ++k)
          lists[r - 1].push_back((*list)[k].toInt(-kMaxIndex, kMaxIndex, "a polyline index"));
      }
    t.keep = lists;
    return t;
  }
  if (const auto e = node.find("every")) t.every = e->toInt(1, kMaxIndex);
  if (const auto o = node.find("offsets")) {
    o->requireArray(3, "an array of 3 offsets, one per family");
    if (o->size() != 3) o->failValue("an array of 3 offsets, one per family");
    for (int r = 0; r < 3; ++r)
      t.offsets[r] =
          (*o)[r].toInt(0, t.every - 1, "an offset in [0, " + std::to_string(t.every - 1) + "]");
  }
  return t;
}

RepetitionOptions readRepetition(const JsonNode& node) {
  RepetitionOptions r;
  if (node.json().is_boolean()) return r;  // caller handles false
  if (!node.json().is_object()) node.failValue("true, false or an object {tolerance, mirror}");
  node.requireObject({"tolerance", "mirror"});
  if (const auto v = node.find("tolerance")) r.tolerance = positive(*v);
  if (const auto v = node.find("mirror")) r.mirror = v->toBool();
  return r;
}

}  // namespace

bool TriHexOptions::keeps(int family, int index) const {
  if (keep) {
    const auto& l = (*keep)[family - 1];
    for (int i : l)
      if (i == index) return true;
    return false;
  }
  return lattice::selectsIndex(index, every, offsets[family - 1]);
}

double metresPerUnit(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "mm") return 1e-3;
  if (units == "cm") return 1e-2;
  if (units == "in") return 0.0254;
  if (units == "ft") return 0.3048;
  throw std::invalid_argument("metresPerUnit: unknown unit \"" + units +
                              "\" (expected m, cm, mm, in or ft)");
}

ExportOptions ExportOptions::all() {
  ExportOptions o;
  o.step = o.iges = o.layout = o.cutlist = true;
  o.profiles = ProfileOptions{};
  o.strips = StripOptions{};
  // Not repetition: its class columns would shift cutlist.csv's `nodes` column; it is on only
  // when an export block asks for it.
  return o;
}

ExportOptions parseExportOptions(const nlohmann::json& exportBlock,
                                 const std::string& fileForMessages) {
  const JsonNode ex(exportBlock, fileForMessages, "export");
  if (!exportBlock.is_object()) ex.failValue("an object");
  ex.requireObject(
      {"step", "iges", "layout", "cutlist", "profiles", "strips", "sheet", "trihex", "repetition"});
  ExportOptions o;
  o.file = fileForMessages;
  if (const auto v = ex.find("step")) o.step = v->toBool();
  if (const auto v = ex.find("iges")) o.iges = v->toBool();
  if (const auto v = ex.find("layout")) o.layout = v->toBool();
  if (const auto v = ex.find("cutlist")) o.cutlist = v->toBool();
  if (const auto pr = ex.find("profiles")) {
    pr->requireObject({"depth", "thickness"});
    ProfileOptions p;
    if (const auto v = pr->find("depth")) p.depth = positive(*v);
    if (const auto v = pr->find("thickness")) p.thickness = positive(*v);
    o.profiles = p;
  }
  if (const auto st = ex.find("strips")) {
    st->requireObject({"height"});
    StripOptions s;
    if (const auto v = st->find("height")) s.height = positive(*v);
    o.strips = s;
  }
  if (const auto sh = ex.find("sheet")) {
    sh->requireObject({"width", "height", "margin"});
    if (const auto v = sh->find("width")) o.sheet.width = positive(*v);
    if (const auto v = sh->find("height")) o.sheet.height = positive(*v);
    if (const auto v = sh->find("margin")) o.sheet.margin = nonNegative(*v);
    if ((o.sheet.width > 0) != (o.sheet.height > 0))
      sh->fail("both width and height (or neither, to fit the largest profile)", "only one");
  }
  if (const auto th = ex.find("trihex")) {
    if (!(th->json().is_boolean() && !th->json().get<bool>())) o.trihex = readTriHex(*th);
  }
  if (const auto rp = ex.find("repetition")) {
    if (!(rp->json().is_boolean() && !rp->json().get<bool>())) o.repetition = readRepetition(*rp);
  }
  if (o.layout && !o.profiles && !o.strips)
    ex.fail("\"profiles\" or \"strips\" with \"layout\": true (nothing to lay out)", "neither");
  return o;
}

}  // namespace hexweb::io::cad
