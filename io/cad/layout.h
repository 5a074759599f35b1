// Flat layout of the cut profiles (issue 5): every rib profile and developed strip placed in
// the XY plane on sheets of a given size (shelf packing), labelled, for layout.step/.svg.
#pragma once

#include <TopoDS_Face.hxx>
#include <array>
#include <gp_Trsf.hxx>
#include <string>
#include <vector>

#include "io/cad/export_options.h"

namespace hexweb::io::cad {

// A profile to cut: a planar face in the XY plane (plane coordinates of its member).
struct LayoutItem {
  std::string name;        // label, "rib L1(3)"
  TopoDS_Face flat;        // in the XY plane
  double thickness = 0.0;  // > 0: a plate of this thickness (ribs); 0: a sheet face (strips)
  int rib = -1;            // index of the rib (its solid is placed), -1 for a strip
};

struct Placement {
  int item = -1;
  int sheet = 0;     // 0-based
  gp_Trsf trsf;      // from the item's XY position to its place in layout space
  double width = 0;  // size of the placed bounding box
  double height = 0;
  // Outline of the placed profile, one closed polygon per wire, for the SVG.
  std::vector<std::vector<std::array<double, 2>>> outline;
};

struct Layout {
  double sheetWidth = 0.0;
  double sheetHeight = 0.0;
  double margin = 0.0;
  double sheetPitch = 0.0;  // sheet s occupies y in [s·pitch, s·pitch + sheetHeight]
  int sheets = 0;
  std::vector<Placement> placements;  // one per item, in item order
};

// Places every item, each turned so its longest extent runs along X. Throws io::InputError
// "FILE: export.sheet: ..." when a profile does not fit on a sheet with its margins.
Layout packLayout(const std::vector<LayoutItem>& items, const SheetOptions& sheet,
                  const std::string& file);

// SVG drawing of the layout (one group per sheet, outlines and labels), in model units with
// the physical size declared from `units` ("m", "mm", ...).
std::string layoutSvg(const std::vector<LayoutItem>& items, const Layout& layout,
                      const std::string& units);

}  // namespace hexweb::io::cad
