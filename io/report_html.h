// report.html of a run (issue 7): one self-contained page (three.js and the viewer inlined, no
// network at view time) showing the web in 3D, colored by family or by the quality figures of
// the paper's Fig. 11 per polyline, with the reference surface, the boundary curve, the fitted
// planes and circles, the quality table and the Fig. 4 triviality picture (Z and its
// projections onto the planes, or segments along an ideal Z's direction). Opened with
// ?still=top|front|iso[&color=KEY] it shows one fixed view for a PNG (io/viewer/render_still.mjs).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "io/cad/repetition.h"
#include "kernel/analysis/quality.h"
#include "kernel/lattice/web.h"
#include "kernel/reference/surface.h"

namespace hexweb::io {

// Figures of one polyline, as the page colors it (absent where they do not apply).
struct PolylineFigures {
  std::optional<double> kappaG;       // max κg over its interior vertices (for its own family)
  std::optional<double> planarity;    // planarityOf, or horizontality/verticality when asked
  std::optional<double> circularity;  // circularityOf (>= 4 vertices)
  std::optional<double> fairnessII;   // max ‖v0−2v1+v2‖ over its stencils
  std::optional<double> fairnessIII;  // max ‖v0−3v1+3v2−v3‖
  std::optional<double> distance;     // max distance of its vertices to the reference
};

// Per family (0..2), per polyline of web.lattice.polylines(r): the figures. `vertexDistance`
// (#V, may be null) is the distance of each vertex to the reference surface.
std::array<std::vector<PolylineFigures>, 3> polylineFigures(
    const lattice::Web& web, const std::vector<double>* vertexDistance);

// The color code of every hexweb picture (value/max from 0 to 1, blue → red) as RGB in [0, 1] at
// evenly spaced stops, interpolated linearly by the page.
const std::vector<std::array<double, 3>>& heatStops();

// The page. `surface` and `boundary` may be null; `q` is the run's quality (measureQuality).
// `untrimmed` (may be null): `web` is trimmed to the boundary curve and this is the optimized
// web it was cut from (same lattice coordinates); its edges that `web` does not have, the margin
// past the curve, are a layer of their own, off at first. `repetition` (may be null): the
// repetition classes of the exported members and ribs (io/cad/repetition.h); the page then
// offers "repetition class" as a colouring and shows each member's classes. `guides`: curves
// on the web (an evolution's guide curves), drawn with the boundary curve.
std::string reportHtml(const lattice::Web& web, const analysis::QualityReport& q,
                       const reference::Surface* surface, const reference::BoundaryCurve* boundary,
                       const std::string& title, const lattice::Web* untrimmed = nullptr,
                       const cad::Repetition* repetition = nullptr,
                       const std::vector<const reference::BoundaryCurve*>& guides = {});

}  // namespace hexweb::io
