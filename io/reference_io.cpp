#include "io/reference_io.h"

#include <signal.h>
#include <unistd.h>

#include <BRepAdaptor_Curve.hxx>
#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GCPnts_QuasiUniformDeflection.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <OSD.hxx>
#include <Poly_Triangulation.hxx>
#include <RWStl.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/json_reader.h"
#include "io/occt_lock.h"

namespace hexweb::io {

std::mutex& occtTranslatorMutex() {
  static std::mutex m;
  return m;
}

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what);
}

std::string extensionOf(const fs::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void requireFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "file not found");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file");
}

std::string readAll(const fs::path& file) {
  requireFile(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool isCad(const std::string& ext) {
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep" ||
         ext == ".brp";
}

double diagonalOf(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  if (box.IsVoid()) return 0.0;
  return std::sqrt(box.SquareExtent());
}

// OCCT's translators dereference what a damaged file leaves null (a B-spline surface whose
// control point is missing or of the wrong type): OSD::SetSignal turns the access violation
// into an OSD_SIGSEGV exception (a Standard_Failure) thrown at the nearest OCC_CATCH_SIGNALS,
// which the caller reports as a bad file instead of a crash. Floating-point traps stay off.
// OSD::SetSignal also takes over SIGINT, SIGHUP, SIGQUIT, SIGTERM, ...: the process's own
// handlers of every signal but the faults are put back, so Ctrl-C still interrupts (the Python
// module's KeyboardInterrupt, the CLI's default exit) after a CAD file was read.
void catchSignalsInOcct() {
  static const bool installed = [] {
    const int faults[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGSYS};
    std::vector<std::pair<int, struct sigaction>> kept;
    for (int sig = 1; sig < 32; ++sig) {
      if (std::find(std::begin(faults), std::end(faults), sig) != std::end(faults)) continue;
      struct sigaction old {};
      if (sigaction(sig, nullptr, &old) == 0) kept.emplace_back(sig, old);
    }
    OSD::SetSignal(Standard_False);
    for (const auto& [sig, old] : kept) sigaction(sig, &old, nullptr);
    return true;
  }();
  (void)installed;
}

// Reads any STEP/IGES/BREP shape in metres.
TopoDS_Shape readCad(const fs::path& file) {
  requireFile(file);
  const std::lock_guard<std::mutex> lock(occtTranslatorMutex());
  const std::string ext = extensionOf(file);
  TopoDS_Shape shape;
  catchSignalsInOcct();
  try {
    OCC_CATCH_SIGNALS
    if (ext == ".step" || ext == ".stp") {
      STEPControl_Reader reader;  // its constructor registers the parameters set next
      Interface_Static::SetCVal("xstep.cascade.unit", "M");  // results in metres
      const IFSelect_ReturnStatus st = reader.ReadFile(file.string().c_str());
      if (st != IFSelect_RetDone) fail(file, "not a readable STEP file");
      if (reader.TransferRoots() == 0) fail(file, "the STEP file holds no transferable shape");
      shape = reader.OneShape();
    } else if (ext == ".iges" || ext == ".igs") {
      IGESControl_Reader reader;
      Interface_Static::SetCVal("xstep.cascade.unit", "M");  // results in metres
      const IFSelect_ReturnStatus st = reader.ReadFile(file.string().c_str());
      if (st != IFSelect_RetDone) fail(file, "not a readable IGES file");
      if (reader.TransferRoots() == 0) fail(file, "the IGES file holds no transferable shape");
      shape = reader.OneShape();
    } else if (ext == ".brep" || ext == ".brp") {
      BRep_Builder builder;
      if (!BRepTools::Read(shape, file.string().c_str(), builder))
        fail(file, "not a readable BREP file");
    } else {
      fail(file, "unknown CAD extension '" + ext + "' (expected .step, .stp, .iges, .igs, .brep)");
    }
  } catch (const Standard_Failure& e) {
    fail(file, std::string("OpenCASCADE failed to read it: ") + e.GetMessageString());
  }
  if (shape.IsNull()) fail(file, "the file holds no shape");
  return shape;
}

reference::Surface meshSurface(const fs::path& file, const Eigen::MatrixX3d& V,
                               const Eigen::MatrixX3i& F) {
  try {
    return reference::Surface::fromMesh(V, F);
  } catch (const std::invalid_argument& e) {
    fail(file, e.what());
  }
}

// ---- OBJ: v and f records (f a, a/t, a//n, a/t/n; negative = relative; polygons as fans).
reference::Surface readObj(const fs::path& file) {
  const std::string text = readAll(file);
  std::istringstream in(text);
  std::vector<double> v;
  struct Face {
    std::vector<long> ids;
    int line;
  };
  std::vector<Face> faces;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    const std::string where = "line " + std::to_string(lineNo) + ": ";
    if (key == "v") {
      std::string tok;
      const long vertex = static_cast<long>(v.size() / 3) + 1;
      for (int k = 0; k < 3; ++k) {
        if (!(ls >> tok))
          fail(file, where + "vertex " + std::to_string(vertex) + " needs 3 coordinates");
        char* end = nullptr;
        const double x = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0')
          fail(file,
               where + "vertex " + std::to_string(vertex) + ": '" + tok + "' is not a number");
        if (!std::isfinite(x)) fail(file, where + "NaN or inf in vertex " + std::to_string(vertex));
        v.push_back(x);
      }
    } else if (key == "f") {
      Face f{{}, lineNo};
      std::string tok;
      const long nv = static_cast<long>(v.size() / 3);
      while (ls >> tok) {
        const std::string head = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        const long id = std::strtol(head.c_str(), &end, 10);
        if (head.empty() || *end != '\0' || id == 0)
          fail(file, where + "bad face vertex '" + tok + "'");
        f.ids.push_back(id < 0 ? nv + id + 1 : id);  // relative: -1 is the last vertex so far
      }
      if (f.ids.size() < 3)
        fail(file, where + "a face needs at least 3 vertices, got " + std::to_string(f.ids.size()));
      faces.push_back(std::move(f));
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ...: not needed for a reference surface.
  }
  const long nv = static_cast<long>(v.size() / 3);
  if (nv == 0) fail(file, "no vertices ('v' lines)");
  if (faces.empty()) fail(file, "no faces ('f' lines)");
  std::size_t ntri = 0;
  for (const Face& f : faces) {
    for (long id : f.ids)
      if (id < 1 || id > nv)
        fail(file, "line " + std::to_string(f.line) + ": face index " + std::to_string(id) +
                       " out of range (" + std::to_string(nv) + " vertices)");
    ntri += f.ids.size() - 2;
  }
  Eigen::MatrixX3d V(nv, 3);
  for (long i = 0; i < nv; ++i) V.row(i) << v[3 * i], v[3 * i + 1], v[3 * i + 2];
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(ntri), 3);
  Eigen::Index t = 0;
  for (const Face& f : faces)
    for (std::size_t k = 1; k + 1 < f.ids.size(); ++k)
      F.row(t++) << static_cast<int>(f.ids[0] - 1), static_cast<int>(f.ids[k] - 1),
          static_cast<int>(f.ids[k + 1] - 1);
  return meshSurface(file, V, F);
}

// ---- STL (ASCII or binary) through OCCT.
reference::Surface readStl(const fs::path& file) {
  requireFile(file);
  // OCCT's binary reader trusts the triangle count in the header and keeps reading (and
  // allocating) past a wrong one: check it against the file size first. A file that is not
  // 84 + 50 n bytes must be ASCII ("solid" and printable text).
  fs::path readFrom = file;
  std::unique_ptr<fs::path, void (*)(fs::path*)> copy(nullptr, [](fs::path* p) {
    std::error_code ignored;
    fs::remove(*p, ignored);
    delete p;
  });
  {
    std::ifstream in(file, std::ios::binary);
    std::string head(512, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) fail(file, "cannot read its size");
    uint32_t count = 0;
    if (head.size() >= 84) std::memcpy(&count, head.data() + 80, 4);  // little endian (x86)
    const bool binary = head.size() >= 84 && size == 84 + 50 * static_cast<uint64_t>(count);
    const bool ascii =
        head.rfind("solid", 0) == 0 && std::all_of(head.begin(), head.end(), [](unsigned char c) {
          return c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127);
        });
    if (!binary && !ascii)
      fail(file, "not a valid STL file: as binary STL its header counts " + std::to_string(count) +
                     " triangles, which need 84 + 50 x " + std::to_string(count) + " = " +
                     std::to_string(84 + 50 * static_cast<uint64_t>(count)) +
                     " bytes, but it has " + std::to_string(size) +
                     "; and it is not ASCII STL (\"solid\" and text)");
    // OCCT's ASCII reader compares keywords past the end of a last line that has no newline
    // and is shorter than the keyword (a heap over-read, found by fuzz_stl under ASan): read a
    // copy that ends with one.
    if (!binary && size > 0) {
      in.clear();
      in.seekg(-1, std::ios::end);
      char last = '\n';
      in.get(last);
      if (last != '\n') {
        static std::atomic<int> counter{0};
        copy.reset(
            new fs::path(fs::temp_directory_path() / ("hexweb-stl-" + std::to_string(::getpid()) +
                                                      "-" + std::to_string(counter++) + ".stl")));
        in.seekg(0);
        std::ofstream out(*copy, std::ios::binary);
        out << in.rdbuf() << '\n';
        out.close();
        if (!out) fail(file, "cannot make a newline-terminated copy in " + copy->string());
        readFrom = *copy;
      }
    }
  }
  Handle(Poly_Triangulation) tri;
  try {
    tri = RWStl::ReadFile(readFrom.string().c_str());
  } catch (const Standard_Failure& e) {
    fail(file, std::string("not a readable STL file: ") + e.GetMessageString());
  }
  if (tri.IsNull()) fail(file, "not a readable STL file");
  if (tri->NbTriangles() == 0) fail(file, "the STL file holds no triangles");
  Eigen::MatrixX3d V(tri->NbNodes(), 3);
  for (int i = 1; i <= tri->NbNodes(); ++i) {
    const gp_Pnt p = tri->Node(i);
    V.row(i - 1) << p.X(), p.Y(), p.Z();
  }
  Eigen::MatrixX3i F(tri->NbTriangles(), 3);
  for (int t = 1; t <= tri->NbTriangles(); ++t) {
    int a, b, c;
    tri->Triangle(t).Get(a, b, c);
    F.row(t - 1) << a - 1, b - 1, c - 1;
  }
  return meshSurface(file, V, F);
}

// ---- PLY (ascii, binary_little_endian, binary_big_endian); OCCT 7.6 has no PLY reader.
class PlyData {
 public:
  enum class Format { Ascii, Little, Big };
  PlyData(const fs::path& file, const std::string& text, std::size_t pos, Format format)
      : file_(file), text_(text), pos_(pos), format_(format) {}

  // One scalar of PLY type `type`; `what` names the element for messages.
  double read(const std::string& type, const std::string& what) {
    if (format_ == Format::Ascii) {
      while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      if (pos_ >= text_.size()) fail(file_, "unexpected end of file in " + what);
      std::size_t end = pos_;
      while (end < text_.size() && !std::isspace(static_cast<unsigned char>(text_[end]))) ++end;
      const std::string tok = text_.substr(pos_, end - pos_);
      pos_ = end;
      char* stop = nullptr;
      const double x = std::strtod(tok.c_str(), &stop);
      if (*stop != '\0') fail(file_, what + ": '" + tok + "' is not a number");
      return x;
    }
    const std::size_t n = sizeOf(type);
    if (pos_ + n > text_.size()) fail(file_, "unexpected end of file in " + what);
    unsigned char b[8];
    std::memcpy(b, text_.data() + pos_, n);
    pos_ += n;
    const bool little = format_ == Format::Little;
    const uint16_t one = 1;
    const bool hostLittle = *reinterpret_cast<const unsigned char*>(&one) == 1;
    if (little != hostLittle) std::reverse(b, b + n);
    if (type == "char" || type == "int8") return static_cast<int8_t>(b[0]);
    if (type == "uchar" || type == "uint8") return b[0];
    auto as = [&](auto x) {
      std::memcpy(&x, b, sizeof x);
      return static_cast<double>(x);
    };
    if (type == "short" || type == "int16") return as(int16_t{});
    if (type == "ushort" || type == "uint16") return as(uint16_t{});
    if (type == "int" || type == "int32") return as(int32_t{});
    if (type == "uint" || type == "uint32") return as(uint32_t{});
    if (type == "float" || type == "float32") return as(float{});
    return as(double{});
  }

  static std::size_t sizeOf(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
        type == "float32")
      return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
  }

 private:
  const fs::path& file_;
  const std::string& text_;
  std::size_t pos_;
  Format format_;
};

reference::Surface readPly(const fs::path& file) {
  const std::string text = readAll(file);
  struct Property {
    std::string name, type, countType;  // countType set for lists
  };
  struct Element {
    std::string name;
    long count = 0;
    std::vector<Property> props;
  };
  std::vector<Element> elements;
  PlyData::Format format = PlyData::Format::Ascii;
  std::size_t pos = 0;
  int lineNo = 0;
  bool sawFormat = false, ended = false;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string line = text.substr(pos, eol - pos);
    pos = std::min(eol + 1, text.size());
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++lineNo;
    const std::string where = "header line " + std::to_string(lineNo) + ": ";
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (lineNo == 1) {
      if (key != "ply") fail(file, "not a PLY file (it does not start with 'ply')");
      continue;
    }
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        format = PlyData::Format::Ascii;
      else if (f == "binary_little_endian")
        format = PlyData::Format::Little;
      else if (f == "binary_big_endian")
        format = PlyData::Format::Big;
      else
        fail(file, where + "unknown format '" + f + "'");
      sawFormat = true;
    } else if (key == "element") {
      Element e;
      if (!(ls >> e.name >> e.count) || e.count < 0) fail(file, where + "bad element line");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail(file, where + "property before any element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        ls >> p.countType >> p.type >> p.name;
        if (PlyData::sizeOf(p.countType) == 0 || PlyData::sizeOf(p.type) == 0 || p.name.empty())
          fail(file, where + "bad list property");
      } else {
        p.type = t;
        ls >> p.name;
        if (PlyData::sizeOf(p.type) == 0 || p.name.empty())
          fail(file, where + "unknown property type '" + t + "'");
      }
      elements.back().props.push_back(p);
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      fail(file, where + "unexpected '" + key + "'");
    }
  }
  if (!ended) fail(file, "truncated header (no end_header)");
  if (!sawFormat) fail(file, "header has no format line");

  PlyData data(file, text, pos, format);
  std::vector<double> xyz;
  std::vector<std::array<int, 3>> tris;
  long nv = -1;
  for (const Element& e : elements) {
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const std::string& n = e.props[k].name;
      if (isVertex && n == "x") ix = static_cast<int>(k);
      if (isVertex && n == "y") iy = static_cast<int>(k);
      if (isVertex && n == "z") iz = static_cast<int>(k);
      if (isFace && (n == "vertex_indices" || n == "vertex_index") && !e.props[k].countType.empty())
        iface = static_cast<int>(k);
    }
    if (isVertex && (ix < 0 || iy < 0 || iz < 0))
      fail(file, "element vertex lacks one of the properties x, y, z");
    if (isFace && iface < 0) fail(file, "element face lacks a list property vertex_indices");
    if (isFace && nv < 0) fail(file, "element face comes before element vertex");
    if (isVertex) nv = e.count;
    for (long i = 0; i < e.count; ++i) {
      const std::string what = e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
      double p[3] = {0, 0, 0};
      std::vector<long> ids;
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& pr = e.props[k];
        if (pr.countType.empty()) {
          const double x = data.read(pr.type, what);
          if (static_cast<int>(k) == ix) p[0] = x;
          if (static_cast<int>(k) == iy) p[1] = x;
          if (static_cast<int>(k) == iz) p[2] = x;
          continue;
        }
        const double count = data.read(pr.countType, what);
        if (count < 0 || count != std::floor(count)) fail(file, what + ": bad list length");
        for (long j = 0; j < static_cast<long>(count); ++j) {
          const double x = data.read(pr.type, what);
          if (static_cast<int>(k) == iface) ids.push_back(static_cast<long>(x));
        }
      }
      if (isVertex) {
        for (double c : p)
          if (!std::isfinite(c)) fail(file, "NaN or inf in vertex " + std::to_string(i));
        xyz.insert(xyz.end(), p, p + 3);
      }
      if (isFace) {
        if (ids.size() < 3)
          fail(file,
               what + ": a face needs at least 3 vertices, got " + std::to_string(ids.size()));
        for (long id : ids)
          if (id < 0 || id >= nv)
            fail(file, what + ": vertex index " + std::to_string(id) + " out of range (" +
                           std::to_string(nv) + " vertices)");
        for (std::size_t j = 1; j + 1 < ids.size(); ++j)
          tris.push_back(
              {static_cast<int>(ids[0]), static_cast<int>(ids[j]), static_cast<int>(ids[j + 1])});
      }
    }
  }
  if (nv <= 0) fail(file, "no vertices (element vertex missing or empty)");
  if (tris.empty()) fail(file, "no faces (element face missing or empty)");
  Eigen::MatrixX3d V(nv, 3);
  for (long i = 0; i < nv; ++i) V.row(i) << xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2];
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    F.row(static_cast<Eigen::Index>(t)) << tris[t][0], tris[t][1], tris[t][2];
  return meshSurface(file, V, F);
}

// ---- Boundary curves.
reference::BoundaryCurve readJsonBoundary(const fs::path& file) {
  // The shared reader: syntax errors with line and column, and numbers that overflow a double
  // (out_of_range 406, found by tests/fuzz/cli_mutation.py), as InputError naming the file.
  const nlohmann::json j = parseJsonText(readAll(file), file.string());
  if (!j.is_object()) fail(file, "expected a JSON object {\"points\": [...], \"closed\": ...}");
  if (!j.contains("points")) fail(file, "points: missing");
  const nlohmann::json& pts = j["points"];
  if (!pts.is_array()) fail(file, "points: expected an array of [x, y, z]");
  bool closed = false;
  if (j.contains("closed")) {
    if (!j["closed"].is_boolean()) fail(file, "closed: expected true or false");
    closed = j["closed"].get<bool>();
  }
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const nlohmann::json& p = pts[i];
    const std::string field = "points[" + std::to_string(i) + "]";
    if (!p.is_array() || p.size() != 3) fail(file, field + ": expected [x, y, z]");
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) {
      if (!p[k].is_number()) fail(file, field + ": expected 3 numbers");
      q[k] = p[k].get<double>();
    }
    points.push_back(q);
  }
  try {
    return reference::BoundaryCurve(std::move(points), closed);
  } catch (const std::invalid_argument& e) {
    fail(file, std::string("points: ") + e.what());
  }
}

reference::BoundaryCurve readCadBoundary(const fs::path& file) {
  const TopoDS_Shape shape = readCad(file);
  const double diag = diagonalOf(shape);
  const double tol = std::max(1e-7, 1e-6 * diag);
  std::vector<TopoDS_Edge> edges;
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  if (!faces.IsEmpty()) {  // a surface: its free boundary
    ShapeAnalysis_FreeBounds fb(shape, tol);
    for (const TopoDS_Compound& c : {fb.GetClosedWires(), fb.GetOpenWires()})
      for (TopExp_Explorer e(c, TopAbs_EDGE); e.More(); e.Next())
        edges.push_back(TopoDS::Edge(e.Current()));
  } else {
    TopTools_IndexedMapOfShape map;
    TopExp::MapShapes(shape, TopAbs_EDGE, map);
    for (int i = 1; i <= map.Extent(); ++i) edges.push_back(TopoDS::Edge(map(i)));
  }
  if (edges.empty()) fail(file, "the file holds no edges");

  // Each edge finely as a polyline in its own direction, then chained by matching endpoints.
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  for (const TopoDS_Edge& edge : edges) {
    if (BRep_Tool::Degenerated(edge)) continue;
    try {
      BRepAdaptor_Curve curve(edge);
      GCPnts_QuasiUniformDeflection sampler(curve, 1e-4 * diag, curve.FirstParameter(),
                                            curve.LastParameter());
      if (!sampler.IsDone() || sampler.NbPoints() < 2) fail(file, "cannot sample an edge");
      std::vector<Eigen::Vector3d> piece;
      for (int i = 1; i <= sampler.NbPoints(); ++i) {
        const gp_Pnt p = sampler.Value(i);
        piece.emplace_back(p.X(), p.Y(), p.Z());
      }
      if (edge.Orientation() == TopAbs_REVERSED) std::reverse(piece.begin(), piece.end());
      pieces.push_back(std::move(piece));
    } catch (const Standard_Failure& e) {
      fail(file, std::string("cannot sample an edge: ") + e.GetMessageString());
    }
  }
  if (pieces.empty()) fail(file, "the file holds only degenerate edges");
  std::vector<char> used(pieces.size(), 0);
  std::vector<Eigen::Vector3d> chain = pieces[0];
  used[0] = 1;
  std::size_t left = pieces.size() - 1;
  for (bool grew = true; grew && left > 0;) {
    grew = false;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (used[i]) continue;
      std::vector<Eigen::Vector3d> p = pieces[i];
      if ((p.back() - chain.back()).norm() <= tol) std::reverse(p.begin(), p.end());
      if ((p.front() - chain.back()).norm() <= tol) {
        chain.insert(chain.end(), p.begin() + 1, p.end());
      } else {
        if ((p.front() - chain.front()).norm() <= tol) std::reverse(p.begin(), p.end());
        if ((p.back() - chain.front()).norm() > tol) continue;
        chain.insert(chain.begin(), p.begin(), p.end() - 1);
      }
      used[i] = 1;
      --left;
      grew = true;
    }
  }
  if (left > 0)
    fail(file, "the edges form more than one chain (" + std::to_string(left) +
                   " edges not connected to the first); a boundary must be one connected curve");
  const bool closed = chain.size() > 2 && (chain.back() - chain.front()).norm() <= tol;
  if (closed) chain.pop_back();
  try {
    return reference::BoundaryCurve(std::move(chain), closed);
  } catch (const std::invalid_argument& e) {
    fail(file, e.what());
  }
}

}  // namespace

TopoDS_Shape readShape(const std::filesystem::path& file) {
  const std::string ext = extensionOf(file);
  if (!isCad(ext))
    fail(file, "unknown CAD extension '" + ext + "' (expected .step, .stp, .iges, .igs, .brep)");
  TopoDS_Shape shape = readCad(file);
  TopExp_Explorer faces(shape, TopAbs_FACE);
  if (!faces.More())
    fail(file,
         "the shape has no faces (OpenCASCADE translated no surface from it: an empty, "
         "incomplete or damaged file)");
  return shape;
}

reference::Surface readSurface(const std::filesystem::path& file, double deflection) {
  if (!(deflection >= 0.0) || !std::isfinite(deflection))
    fail(file, "mesh deflection must be >= 0, got " + std::to_string(deflection));
  const std::string ext = extensionOf(file);
  if (isCad(ext)) {
    const TopoDS_Shape shape = readShape(file);
    if (deflection == 0.0) deflection = 1e-3 * diagonalOf(shape);
    if (!(deflection > 0.0)) fail(file, "the shape has zero size");
    try {
      return reference::Surface::fromShape(shape, deflection, true);
    } catch (const std::invalid_argument& e) {
      fail(file, e.what());
    } catch (const Standard_Failure& e) {
      fail(file, std::string("tessellation failed: ") + e.GetMessageString());
    }
  }
  if (ext == ".obj") return readObj(file);
  if (ext == ".stl") return readStl(file);
  if (ext == ".ply") return readPly(file);
  fail(file, "unknown surface format '" + ext +
                 "' (expected .step, .stp, .iges, .igs, .brep, .brp, .obj, .stl or .ply)");
}

reference::BoundaryCurve readBoundary(const std::filesystem::path& file) {
  const std::string ext = extensionOf(file);
  if (ext == ".json") return readJsonBoundary(file);
  if (isCad(ext)) return readCadBoundary(file);
  fail(file,
       "unknown boundary format '" + ext + "' (expected .json, .step, .stp, .iges, .igs, .brep)");
}

reference::BoundaryCurve surfaceBoundary(const reference::Surface& surface) {
  std::vector<std::vector<Eigen::Vector3d>> loops = surface.boundaryLoops();
  if (loops.empty())
    throw InputError(
        "reference.boundary: \"surface-boundary\" but the reference surface has no boundary "
        "(a closed surface); give a boundary curve file");
  return reference::BoundaryCurve(std::move(loops.front()), true);
}

std::vector<reference::BoundaryCurve> surfaceBoundaries(const reference::Surface& surface) {
  std::vector<reference::BoundaryCurve> out;
  for (auto& loop : surface.boundaryLoops()) out.emplace_back(std::move(loop), true);
  return out;
}

}  // namespace hexweb::io
