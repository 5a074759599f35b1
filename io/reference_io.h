// Reading reference surfaces and boundary curves (ARCHITECTURE.md, job field `reference`).
// Every problem with a file is an io::InputError whose message starts with the file name.
// Lengths are returned in metres: CAD files are converted from their own units.
#pragma once

#include <TopoDS_Shape.hxx>
#include <filesystem>

#include "io/job.h"
#include "kernel/reference/surface.h"

namespace hexweb::io {

// STEP (.step/.stp), IGES (.iges/.igs) or BREP (.brep/.brp); the shape must have faces.
TopoDS_Shape readShape(const std::filesystem::path& file);

// A reference surface from STEP/IGES/BREP (tessellated with `deflection`, 0 = 1e-3 of the
// bounding-box diagonal, closest points refined on the exact faces) or from a triangle mesh:
// OBJ, STL (ASCII or binary), PLY (ASCII or binary). The extension decides, case-insensitively.
reference::Surface readSurface(const std::filesystem::path& file, double deflection = 0.0);

// A boundary curve: JSON {"points": [[x,y,z], ...], "closed": true|false (default false)}, or
// the edges of a STEP/IGES/BREP file chained into one curve (a shape with faces: its free
// boundary), sampled finely; closed when the chain's ends meet.
reference::BoundaryCurve readBoundary(const std::filesystem::path& file);

// The longest boundary loop of the surface as a closed curve ("surface-boundary" in jobs).
// Throws InputError when the surface has no boundary (a closed surface).
reference::BoundaryCurve surfaceBoundary(const reference::Surface& surface);
// Every boundary loop of the surface (a cylinder-topology reference: its two rims).
std::vector<reference::BoundaryCurve> surfaceBoundaries(const reference::Surface& surface);

}  // namespace hexweb::io
