#include "io/cad/export.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESCAFControl_Writer.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_LevelListEntity.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <Standard_Failure.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TransferBRep.hxx>
#include <TransferBRep_ShapeMapper.hxx>
#include <Transfer_FinderProcess.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_LayerTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <chrono>
#include <cstdio>
#include <gp_Pnt.hxx>
#include <mutex>
#include <sstream>

#include "io/job.h"
#include "io/occt_lock.h"

namespace hexweb::io::cad {

namespace fs = std::filesystem;

namespace {

// Sets translator statics for one write and puts the old values back afterwards, so other
// STEP/IGES users in the process see their own settings.
class StaticSettings {
 public:
  void set(const char* name, const std::string& value) {
    old_.emplace_back(name, Interface_Static::CVal(name));
    Interface_Static::SetCVal(name, value.c_str());
  }
  ~StaticSettings() {
    for (auto it = old_.rbegin(); it != old_.rend(); ++it)
      Interface_Static::SetCVal(it->first.c_str(), it->second.c_str());
  }

 private:
  std::vector<std::pair<std::string, std::string>> old_;
};

std::string stepUnit(const std::string& u) {
  if (u == "mm") return "MM";
  if (u == "cm") return "CM";
  if (u == "in") return "INCH";
  if (u == "ft") return "FT";
  return "M";
}

std::string igesUnit(const std::string& u) { return u == "in" ? "IN" : stepUnit(u); }

Quantity_Color familyColor(int family) {
  switch (family) {
    case 1:
      return Quantity_Color(0.85, 0.20, 0.20, Quantity_TOC_RGB);
    case 2:
      return Quantity_Color(0.20, 0.65, 0.25, Quantity_TOC_RGB);
    default:
      return Quantity_Color(0.20, 0.35, 0.85, Quantity_TOC_RGB);
  }
}

// An XCAF document in the web's units, built as nested assemblies of named, coloured parts.
class Document {
 public:
  explicit Document(const std::string& units) {
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc_);
    shapes_ = XCAFDoc_DocumentTool::ShapeTool(doc_->Main());
    colors_ = XCAFDoc_DocumentTool::ColorTool(doc_->Main());
    layers_ = XCAFDoc_DocumentTool::LayerTool(doc_->Main());
    XCAFDoc_DocumentTool::SetLengthUnit(doc_, metresPerUnit(units));
  }
  // Closed through the application: doc_->Close() alone leaves the document registered with
  // XCAFApp_Application (and its shapes alive) until the process ends, which a long-lived
  // process exporting many webs would feel (found by LeakSanitizer, issue 12).
  ~Document() {
    if (doc_.IsNull()) return;
    try {
      XCAFApp_Application::GetApplication()->Close(doc_);
    } catch (const Standard_Failure&) {
      // nothing to do in a destructor; the document stays registered
    }
  }
  TDF_Label assembly(const std::string& name, const TDF_Label* parent) {
    const TDF_Label a = shapes_->NewShape();
    TDataStd_Name::Set(a, TCollection_ExtendedString(name.c_str()));
    if (parent) component(*parent, a, name);
    return a;
  }
  // A part of `parent`, or (parent null) a free shape of the document, on layer `layer` if
  // not empty.
  void part(const TDF_Label* parent, const TopoDS_Shape& shape, const std::string& name,
            const Quantity_Color* color, const std::string& layer = {}) {
    // No sub-shape map (makePrepare): nothing looks sub-shapes up, and it is costly.
    const TDF_Label p = shapes_->AddShape(shape, false, false);
    TDataStd_Name::Set(p, TCollection_ExtendedString(name.c_str()));
    if (color) colors_->SetColor(p, *color, XCAFDoc_ColorGen);
    if (!layer.empty()) layers_->SetLayer(p, TCollection_ExtendedString(layer.c_str()));
    if (parent) component(*parent, p, name);
  }
  void finish() { shapes_->UpdateAssemblies(); }
  const Handle(TDocStd_Document) & doc() const { return doc_; }

 private:
  void component(const TDF_Label& parent, const TDF_Label& child, const std::string& name) {
    const TDF_Label c = shapes_->AddComponent(parent, child, TopLoc_Location());
    TDataStd_Name::Set(c, TCollection_ExtendedString(name.c_str()));
  }
  Handle(TDocStd_Document) doc_;
  Handle(XCAFDoc_ShapeTool) shapes_;
  Handle(XCAFDoc_ColorTool) colors_;
  Handle(XCAFDoc_LayerTool) layers_;
};

void writeStep(Document& d, const std::string& units, const fs::path& path) {
  std::lock_guard<std::mutex> lock(occtTranslatorMutex());
  STEPControl_Controller::Init();
  // Before the writer exists: it takes the output unit when it makes its model.
  StaticSettings settings;
  settings.set("write.step.schema", "AP214IS");
  settings.set("write.step.unit", stepUnit(units));
  // No p-curves: every face is a plane or an extrusion, where readers rebuild them at once;
  // writing them costs about a third of the export time.
  settings.set("write.surfacecurve.mode", "Off");
  STEPCAFControl_Writer w;
  w.SetNameMode(true);
  w.SetColorMode(true);
  if (!w.Transfer(d.doc(), STEPControl_AsIs))
    throw std::runtime_error("STEP export: cannot transfer the shapes");
  if (w.Write(path.c_str()) != IFSelect_RetDone)
    throw InputError(path.string() + ": cannot write the STEP file");
}

TopoDS_Edge memberEdge(const Member& m) { return BRepBuilderAPI_MakeEdge(m.curve).Edge(); }

// The web's parts, coloured per family. STEP (`assemblies`): the assembly web with L1, L2, L3
// holding them. IGES has no assemblies (OCCT writes one as a single associativity group, which
// readers import as one object): each part is a free entity with its name (directory-entry label
// and a 406 form 15 name property) on the level of its family (1, 2, 3). Returns each part's
// shape with its family.
std::vector<std::pair<TopoDS_Shape, int>> fillWebDocument(const CadExport& cad, Document& d,
                                                          bool assemblies) {
  std::vector<std::pair<TopoDS_Shape, int>> parts;
  std::array<TDF_Label, 3> fam;
  if (assemblies) {
    const TDF_Label root = d.assembly("web", nullptr);
    for (int r = 0; r < 3; ++r) fam[r] = d.assembly("L" + std::to_string(r + 1), &root);
  }
  auto add = [&](int family, const TopoDS_Shape& shape, const std::string& name) {
    const Quantity_Color c = familyColor(family);
    if (assemblies)
      d.part(&fam[family - 1], shape, name, &c);
    else
      d.part(nullptr, shape, name, &c, std::to_string(family));
    parts.emplace_back(shape, family);
  };
  for (const Member& m : cad.set.members) add(m.family, memberEdge(m), m.name);
  for (const Rib& r : cad.ribs) add(cad.set.members[r.member].family, r.solid, r.name);
  for (const Strip& s : cad.strips) add(cad.set.members[s.member].family, s.face, s.name);
  d.finish();
  return parts;
}

std::string num(double v, int digits = 12) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

CadExport buildExport(const lattice::Web& web, const ExportOptions& options) {
  CadExport cad;
  cad.units = web.units;
  cad.set = buildMembers(web, options);
  if (options.profiles) {
    cad.ribs = buildRibs(cad.set, *options.profiles, options.file);
    cad.thickness = options.profiles->thickness;
  }
  if (options.strips) cad.strips = buildStrips(cad.set, *options.strips);
  if (options.layout) {
    for (size_t k = 0; k < cad.ribs.size(); ++k)
      cad.layoutItems.push_back(
          {cad.ribs[k].name, cad.ribs[k].flat, cad.thickness, static_cast<int>(k)});
    for (const Strip& s : cad.strips) cad.layoutItems.push_back({s.name, s.developed, 0.0, -1});
    cad.layout = packLayout(cad.layoutItems, options.sheet, options.file);
  }
  if (options.repetition) cad.repetition = classifyRepetition(cad, *options.repetition);
  return cad;
}

void writeWebStep(const CadExport& cad, const fs::path& path) {
  Document d(cad.units);
  fillWebDocument(cad, d, true);
  writeStep(d, cad.units, path);
}

void writeWebIges(const CadExport& cad, const fs::path& path) {
  Document d(cad.units);
  const auto parts = fillWebDocument(cad, d, false);
  std::lock_guard<std::mutex> lock(occtTranslatorMutex());
  IGESControl_Controller::Init();
  StaticSettings settings;
  settings.set("write.iges.unit", igesUnit(cad.units));
  settings.set("write.iges.brep.mode", "BRep");  // solids as B-rep (MSBO), not faces
  IGESCAFControl_Writer w;
  w.SetNameMode(true);
  w.SetColorMode(true);
  if (!w.Transfer(d.doc())) throw std::runtime_error("IGES export: cannot transfer the shapes");
  // The layers go onto edges and faces; a rib's solid entity gets its family's level here.
  const Handle(Transfer_FinderProcess) fp = w.TransferProcess();
  for (const auto& [shape, family] : parts) {
    Handle(IGESData_IGESEntity) e;
    if (fp->FindTypedTransient(TransferBRep::ShapeMapper(fp, shape),
                               STANDARD_TYPE(IGESData_IGESEntity), e))
      e->InitLevel(Handle(IGESData_LevelListEntity)(), family);
  }
  if (!w.Write(path.c_str())) throw InputError(path.string() + ": cannot write the IGES file");
}

void writeLayoutStep(const CadExport& cad, const fs::path& path) {
  Document d(cad.units);
  const TDF_Label root = d.assembly("layout", nullptr);
  std::vector<TDF_Label> sheets;
  const Layout& L = cad.layout;
  for (int s = 0; s < L.sheets; ++s) {
    sheets.push_back(d.assembly("sheet " + std::to_string(s + 1), &root));
    const double y = s * L.sheetPitch;
    BRepBuilderAPI_MakePolygon rect(gp_Pnt(0, y, 0), gp_Pnt(L.sheetWidth, y, 0),
                                    gp_Pnt(L.sheetWidth, y + L.sheetHeight, 0),
                                    gp_Pnt(0, y + L.sheetHeight, 0), true);
    d.part(&sheets.back(), rect.Wire(), "sheet " + std::to_string(s + 1) + " outline", nullptr);
  }
  for (const Placement& p : L.placements) {
    const LayoutItem& it = cad.layoutItems[p.item];
    // The part itself, moved (a rigid location, no copy): a rib plate from its plane onto
    // z in [0, thickness], a developed strip as it is.
    TopoDS_Shape shape;
    if (it.rib >= 0) {
      const Rib& rib = cad.ribs[it.rib];
      gp_Trsf toFlat;  // member plane -> XY, then up by half the thickness
      toFlat.SetDisplacement(gp::XOY(), rib.plane);  // XY -> plane, as the rib was placed
      toFlat.Invert();
      gp_Trsf up;
      up.SetTranslation(gp_Vec(0, 0, 0.5 * it.thickness));
      shape = rib.solid.Moved(TopLoc_Location(p.trsf * up * toFlat));
    } else {
      shape = it.flat.Moved(TopLoc_Location(p.trsf));
    }
    d.part(&sheets[p.sheet], shape, it.name, nullptr);
  }
  d.finish();
  writeStep(d, cad.units, path);
}

std::string cutlistCsv(const CadExport& cad) {
  std::vector<const Rib*> ribOf(cad.set.members.size(), nullptr);
  std::vector<const Strip*> stripOf(cad.set.members.size(), nullptr);
  for (const Rib& r : cad.ribs) ribOf[r.member] = &r;
  for (const Strip& s : cad.strips) stripOf[s.member] = &s;
  std::ostringstream o;
  o << "member,family,index,part,property,kind,closed,length,developed_length,"
       "plane_nx,plane_ny,plane_nz,plane_d,circle_cx,circle_cy,circle_cz,circle_ax,circle_ay,"
       "circle_az,circle_r,plane_deviation,max_kappa_g,rib_area,strip_straightness,";
  // Repetition classes (before nodes, which stays the last column).
  const Repetition* rep = cad.repetition ? &*cad.repetition : nullptr;
  std::vector<int> ribIndex(cad.set.members.size(), -1);
  for (size_t k = 0; k < cad.ribs.size(); ++k) ribIndex[cad.ribs[k].member] = static_cast<int>(k);
  if (rep) o << "class,class_deviation,rib_class,rib_class_deviation,";
  o << "nodes\n";
  for (size_t i = 0; i < cad.set.members.size(); ++i) {
    const Member& m = cad.set.members[i];
    std::string props;
    for (const auto& p : m.properties) props += (props.empty() ? "" : "+") + p;
    const char* kind = m.kind == MemberKind::Arc            ? "arc"
                       : m.kind == MemberKind::PlanarSpline ? "planar-spline"
                                                            : "spline";
    double developed = m.length;
    if (stripOf[i]) developed = stripOf[i]->developedLength;
    o << csvField(m.name) << "," << m.family << "," << m.index << "," << m.part << ","
      << csvField(props) << "," << kind << "," << (m.closed ? 1 : 0) << "," << num(m.length, 15)
      << "," << num(developed, 15) << ",";
    if (m.plane) {
      const gp_Dir& n = m.plane->Direction();
      const double dd = n.XYZ().Dot(m.plane->Location().XYZ());
      o << num(n.X()) << "," << num(n.Y()) << "," << num(n.Z()) << "," << num(dd) << ",";
    } else {
      o << ",,,,";
    }
    if (m.circle) {
      const auto& c = *m.circle;
      o << num(c.center.x()) << "," << num(c.center.y()) << "," << num(c.center.z()) << ","
        << num(c.axis.x()) << "," << num(c.axis.y()) << "," << num(c.axis.z()) << ","
        << num(c.radius) << ",";
    } else {
      o << ",,,,,,,";
    }
    o << num(m.planeDeviation, 6) << "," << (m.maxKappaG >= 0 ? num(m.maxKappaG, 6) : "") << ","
      << (ribOf[i] ? num(ribOf[i]->area, 9) : "") << ","
      << (stripOf[i] ? num(stripOf[i]->straightnessError, 6) : "") << ",";
    if (rep) {
      o << rep->members.classes[rep->members.classOf[i]].name << ","
        << num(rep->members.deviation[i], 6) << ",";
      const int rb = ribIndex[i];
      if (rb >= 0)
        o << rep->ribs.classes[rep->ribs.classOf[rb]].name << "," << num(rep->ribs.deviation[rb], 6)
          << ",";
      else
        o << ",,";
    }
    std::string nodes;
    for (int nd : m.nodes) {
      double station = 0;
      for (const auto& [mm, s] : cad.set.nodes[nd].members)
        if (mm == static_cast<int>(i)) station = s;
      nodes += (nodes.empty() ? "" : ";") + std::to_string(nd) + "@" + num(station, 10);
    }
    o << nodes << "\n";
  }
  return o.str();
}

std::string nodesCsv(const CadExport& cad) {
  std::ostringstream o;
  o << "node,vertex,x,y,z,members\n";
  for (size_t k = 0; k < cad.set.nodes.size(); ++k) {
    const Node& n = cad.set.nodes[k];
    o << k << "," << n.vertex << "," << num(n.point.x()) << "," << num(n.point.y()) << ","
      << num(n.point.z()) << ",";
    for (size_t q = 0; q < n.members.size(); ++q)
      o << (q ? ";" : "") << cad.set.members[n.members[q].first].name << "@"
        << num(n.members[q].second, 10);
    o << "\n";
  }
  return o.str();
}

ExportSummary addExportFiles(const lattice::Web& web, const ExportOptions& options,
                             OutputDir& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const CadExport cad = buildExport(web, options);
  ExportSummary s;
  s.folder = out.dir();
  if (options.step) {
    writeWebStep(cad, out.stagePath("web.step"));
    s.files.push_back("web.step");
  }
  if (options.iges) {
    writeWebIges(cad, out.stagePath("web.igs"));
    s.files.push_back("web.igs");
  }
  if (options.layout) {
    writeLayoutStep(cad, out.stagePath("layout.step"));
    out.add("layout.svg", layoutSvg(cad.layoutItems, cad.layout, cad.units));
    s.files.push_back("layout.step");
    s.files.push_back("layout.svg");
  }
  if (options.cutlist) {
    out.add("cutlist.csv", cutlistCsv(cad));
    out.add("nodes.csv", nodesCsv(cad));
    s.files.push_back("cutlist.csv");
    s.files.push_back("nodes.csv");
  }
  if (cad.repetition) {
    out.add("classes.csv", classesCsv(cad, *cad.repetition));
    s.files.push_back("classes.csv");
    s.repetition = cad.repetition;
  }
  s.members = static_cast<int>(cad.set.members.size());
  s.ribs = static_cast<int>(cad.ribs.size());
  s.strips = static_cast<int>(cad.strips.size());
  s.nodes = static_cast<int>(cad.set.nodes.size());
  s.sheets = cad.layout.sheets;
  for (const Strip& st : cad.strips)
    s.maxStraightnessError = std::max(s.maxStraightnessError, st.straightnessError);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace hexweb::io::cad
