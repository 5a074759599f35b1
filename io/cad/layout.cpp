#include "io/cad/layout.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <Eigen/Eigenvalues>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "io/job.h"

namespace hexweb::io::cad {

namespace {

using Polygon = std::vector<std::array<double, 2>>;

// The face's wires as polygons (32 samples per edge, in wire order).
std::vector<Polygon> outlineOf(const TopoDS_Face& face) {
  std::vector<Polygon> out;
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) {
    Polygon poly;
    for (BRepTools_WireExplorer e(TopoDS::Wire(w.Current()), face); e.More(); e.Next()) {
      BRepAdaptor_Curve c(e.Current());
      const bool rev = e.Current().Orientation() == TopAbs_REVERSED;
      const int n = c.GetType() == GeomAbs_Line ? 1 : 32;
      for (int k = 0; k < n; ++k) {
        const double s = static_cast<double>(k) / n;
        const double t = rev ? c.LastParameter() - s * (c.LastParameter() - c.FirstParameter())
                             : c.FirstParameter() + s * (c.LastParameter() - c.FirstParameter());
        const gp_Pnt p = c.Value(t);
        poly.push_back({p.X(), p.Y()});
      }
    }
    out.push_back(std::move(poly));
  }
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double unitInMm(const std::string& u) {
  if (u == "mm") return 1;
  if (u == "cm") return 10;
  if (u == "in") return 25.4;
  if (u == "ft") return 304.8;
  return 1000;  // m
}

}  // namespace

Layout packLayout(const std::vector<LayoutItem>& items, const SheetOptions& sheet,
                  const std::string& file) {
  Layout L;
  L.margin = sheet.margin;
  const double m = sheet.margin;
  // Orientation and size of each item: principal axis of its outline along X.
  struct Oriented {
    std::vector<Polygon> outline;  // rotated, min corner at the origin
    gp_Trsf trsf;
    double w = 0, h = 0;
  };
  std::vector<Oriented> o(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    std::vector<Polygon> poly = outlineOf(items[i].flat);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    size_t n = 0;
    for (const auto& p : poly)
      for (const auto& q : p) mean += Eigen::Vector2d(q[0], q[1]), ++n;
    mean /= static_cast<double>(std::max<size_t>(n, 1));
    for (const auto& p : poly)
      for (const auto& q : p) {
        const Eigen::Vector2d d(q[0] - mean.x(), q[1] - mean.y());
        C += d * d.transpose();
      }
    const Eigen::Vector2d axis =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C).eigenvectors().col(1);
    gp_Trsf rot;
    rot.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), -std::atan2(axis.y(), axis.x()));
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (auto& p : poly)
      for (auto& q : p) {
        gp_Pnt r(q[0], q[1], 0);
        r.Transform(rot);
        q = {r.X(), r.Y()};
        x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]);
        y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
      }
    gp_Trsf shift;
    shift.SetTranslation(gp_Vec(-x0, -y0, 0));
    for (auto& p : poly)
      for (auto& q : p) q = {q[0] - x0, q[1] - y0};
    o[i].outline = std::move(poly);
    o[i].trsf = shift * rot;
    o[i].w = x1 - x0;
    o[i].h = y1 - y0;
  }
  double maxW = 0, maxH = 0;
  for (const auto& it : o) maxW = std::max(maxW, it.w), maxH = std::max(maxH, it.h);
  if (sheet.width > 0) {
    L.sheetWidth = sheet.width;
    L.sheetHeight = sheet.height;
  } else {
    L.sheetWidth = maxW + 2 * m;
    L.sheetHeight = std::max(maxH + 2 * m, 0.5 * L.sheetWidth);
  }
  const double W = L.sheetWidth, H = L.sheetHeight;
  for (size_t i = 0; i < items.size(); ++i) {
    auto& it = o[i];
    if (it.w + 2 * m <= W && it.h + 2 * m <= H) continue;
    if (it.h + 2 * m <= W && it.w + 2 * m <= H) {  // fits standing up: turn by 90 degrees
      gp_Trsf turn;
      turn.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), M_PI / 2);
      gp_Trsf shift;
      shift.SetTranslation(gp_Vec(it.h, 0, 0));
      it.trsf = shift * turn * it.trsf;
      for (auto& p : it.outline)
        for (auto& q : p) q = {it.h - q[1], q[0]};
      std::swap(it.w, it.h);
      continue;
    }
    throw InputError(file + ": export.sheet: expected a sheet of at least " +
                     fmt(std::min(it.w, it.h) + 2 * m) + " x " + fmt(std::max(it.w, it.h) + 2 * m) +
                     " to hold " + items[i].name + " with its margins, got " + fmt(W) + " x " +
                     fmt(H));
  }
  // Shelf packing, tallest first.
  std::vector<size_t> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return o[a].h > o[b].h; });
  L.sheetPitch = H + std::max(2 * m, 0.05 * H);
  L.placements.resize(items.size());
  int sheetNo = 0;
  double x = m, y = m, shelf = 0;
  bool empty = true;
  for (size_t i : order) {
    const auto& it = o[i];
    if (x + it.w + m > W + 1e-12 * W) {  // next shelf
      x = m;
      y += shelf + m;
      shelf = 0;
    }
    if (y + it.h + m > H + 1e-12 * H && !empty) {  // next sheet
      ++sheetNo;
      x = m;
      y = m;
      shelf = 0;
    }
    Placement& p = L.placements[i];
    p.item = static_cast<int>(i);
    p.sheet = sheetNo;
    p.width = it.w;
    p.height = it.h;
    const double oy = sheetNo * L.sheetPitch;
    gp_Trsf place;
    place.SetTranslation(gp_Vec(x, oy + y, 0));
    p.trsf = place * it.trsf;
    p.outline = it.outline;
    for (auto& poly : p.outline)
      for (auto& q : poly) q = {q[0] + x, q[1] + oy + y};
    x += it.w + m;
    shelf = std::max(shelf, it.h);
    empty = false;
  }
  L.sheets = items.empty() ? 0 : sheetNo + 1;
  return L;
}

std::string layoutSvg(const std::vector<LayoutItem>& items, const Layout& layout,
                      const std::string& units) {
  const double totalH =
      layout.sheets > 0 ? (layout.sheets - 1) * layout.sheetPitch + layout.sheetHeight : 0.0;
  const double W = layout.sheetWidth;
  const double mm = unitInMm(units);
  const auto Y = [&](double y) { return fmt(totalH - y); };
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(W * mm) << "mm\" height=\""
    << fmt(totalH * mm) << "mm\" viewBox=\"0 0 " << fmt(W) << " " << fmt(totalH) << "\">\n";
  const double stroke = std::max(W, totalH) * 1e-4;
  for (int sh = 0; sh < layout.sheets; ++sh) {
    const double oy = sh * layout.sheetPitch;
    s << "<g id=\"sheet-" << sh + 1 << "\">\n"
      << "  <rect x=\"0\" y=\"" << Y(oy + layout.sheetHeight) << "\" width=\"" << fmt(W)
      << "\" height=\"" << fmt(layout.sheetHeight) << "\" fill=\"none\" stroke=\"#888\" "
      << "stroke-width=\"" << fmt(stroke) << "\"/>\n";
    for (const Placement& p : layout.placements) {
      if (p.sheet != sh) continue;
      s << "  <path d=\"";
      for (const auto& poly : p.outline) {
        for (size_t k = 0; k < poly.size(); ++k)
          s << (k == 0 ? "M" : "L") << fmt(poly[k][0]) << " " << Y(poly[k][1]) << " ";
        s << "Z ";
      }
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const auto& poly : p.outline)
        for (const auto& q : poly)
          x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]),
          y1 = std::max(y1, q[1]);
      const double font = std::max(std::min(0.6 * (y1 - y0), 0.02 * W), 1e-3 * W);
      s << "\" fill=\"none\" stroke=\"#c00\" stroke-width=\"" << fmt(stroke) << "\"/>\n"
        << "  <text x=\"" << fmt(0.5 * (x0 + x1)) << "\" y=\"" << Y(0.5 * (y0 + y1))
        << "\" font-size=\"" << fmt(font) << "\" text-anchor=\"middle\" "
        << "dominant-baseline=\"middle\">" << items[p.item].name << "</text>\n";
    }
    s << "</g>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace hexweb::io::cad
