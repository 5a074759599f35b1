// hexweb._core: the pipeline library (io/pipeline) for Python, wrapped by hexweb/__init__.py.
// Every solve and export runs with the GIL released (variants in a thread pool run in
// parallel); after each iteration the solver's progress hook takes the GIL back to call the
// Python progress callable, to read a cancel event and to let a pending KeyboardInterrupt stop
// the solve. Errors are hexweb.InputError (bad input: the same messages as the CLI, with the
// file and the field) and hexweb.SolveError.
#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "io/pipeline/pipeline.h"
#include "io/report.h"
#include "io/web_io.h"

namespace py = pybind11;
using namespace hexweb;

namespace {

// A web a Python result holds on to, for export() and the arrays.
struct WebHandle {
  lattice::Web web;
};

// A run kept for Result.write(folder): the loaded job and what runJob returned.
struct RunHandle {
  pipeline::LoadedJob job;
  pipeline::RunResult result;
};

struct PlanarHandle {
  std::optional<pipeline::PlanarResult> planar;
  std::optional<pipeline::DeformResult> deform;
};

py::object jsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::dict webArrays(const lattice::Web& w) {
  const lattice::Lattice& L = w.lattice;
  const py::ssize_t n = L.numVertices();
  py::array_t<double> V({n, py::ssize_t(3)});
  py::array_t<int> ij({n, py::ssize_t(2)});
  auto v = V.mutable_unchecked<2>();
  auto q = ij.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) v(k, c) = w.V(k, c);
    q(k, 0) = L.ij(static_cast<int>(k)).i;
    q(k, 1) = L.ij(static_cast<int>(k)).j;
  }
  const auto& tris = L.triangles();
  py::array_t<int> T({py::ssize_t(tris.size()), py::ssize_t(3)});
  auto t = T.mutable_unchecked<2>();
  for (size_t k = 0; k < tris.size(); ++k)
    for (int c = 0; c < 3; ++c) t(k, c) = tris[k][c];
  py::list polylines;
  for (int r = 1; r <= 3; ++r) {
    py::list family;
    for (const lattice::Polyline& p : L.polylines(r)) {
      py::array_t<int> idx(py::ssize_t(p.vertices.size()));
      auto a = idx.mutable_unchecked<1>();
      for (size_t k = 0; k < p.vertices.size(); ++k) a(k) = p.vertices[k];
      family.append(idx);
    }
    polylines.append(family);
  }
  py::dict d;
  d["vertices"] = V;
  d["triangles"] = T;
  d["ij"] = ij;
  d["polylines"] = polylines;
  d["units"] = w.units;
  d["web"] = std::make_shared<WebHandle>(WebHandle{w});
  return d;
}

// The kernel's refusals of the input's geometry, reported as the CLI reports them.
template <class F>
auto naming(const std::string& origin, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    throw io::InputError(origin + ": " + e.what());
  } catch (const std::domain_error& e) {
    throw io::InputError(origin + ": " + e.what());
  }
}

// A solve in a thread pool (RunControl::threads 1): OpenBLAS (CHOLMOD's BLAS) is switched to
// one thread for the rest of the process, once. Its threads busy-wait: with several solves
// calling it at once they took the cores from each other (four variants in a pool: 19 s
// instead of 7 s, 5 million involuntary context switches). A single solve loses about 7%.
void singleThreadedBlas() {
  static const bool done = [] {
    using SetThreads = void (*)(int);
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
    return true;
  }();
  (void)done;
}

std::optional<std::string> textOf(const py::object& text) {
  if (text.is_none()) return std::nullopt;
  return text.cast<std::string>();
}

// body() without the GIL, the kernel's refusals named by `origin`.
template <class F>
void withoutGil(const std::string& origin, F&& body) {
  py::gil_scoped_release release;
  naming(origin, [&] {
    body();
    return 0;
  });
}

// The Python side of a solve's progress: called with the GIL released, takes it per iteration.
class PythonHooks {
 public:
  PythonHooks(py::object progress, py::object cancel)
      : progress_(std::move(progress)), cancel_(std::move(cancel)) {}

  // With the GIL held (before the solve): a cancel already set stops it before its first
  // iteration.
  pipeline::RunControl control() {
    if (!cancel_.is_none() && cancel_.attr("is_set")().cast<bool>()) stop_ = true;
    pipeline::RunControl c;
    c.cancel = &stop_;
    c.progress = [this](const solve::IterationInfo& it, const std::vector<std::string>& names) {
      py::gil_scoped_acquire gil;
      if (error_) return;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // KeyboardInterrupt
        if (!cancel_.is_none() && cancel_.attr("is_set")().cast<bool>()) stop_ = true;
        if (!progress_.is_none()) {
          py::dict terms;
          for (size_t k = 0; k < names.size() && k < it.termEnergies.size(); ++k)
            terms[py::str(names[k])] = it.termEnergies[k];
          py::dict info;
          info["iteration"] = it.iteration;
          info["energy"] = it.energy;
          info["terms"] = terms;
          info["mu"] = it.mu;
          info["accepted"] = it.accepted;
          info["elapsed_s"] = it.elapsedS;
          const py::object r = progress_(info);
          if (py::isinstance<py::bool_>(r) && !r.cast<bool>()) stop_ = true;
        }
      } catch (py::error_already_set& e) {
        error_.emplace(std::move(e));
        stop_ = true;
      }
    };
    return c;
  }
  // With the GIL held: re-raises what the callable raised (or the KeyboardInterrupt).
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

 private:
  py::object progress_, cancel_;
  std::atomic<bool> stop_{false};
  std::optional<py::error_already_set> error_;
};

py::dict runToPython(const std::shared_ptr<RunHandle>& h) {
  const pipeline::RunResult& r = h->result;
  const pipeline::LoadedJob& lj = h->job;
  const analysis::QualityReport& q = r.trimmed ? r.trimmedQuality : r.quality;
  py::dict d = webArrays(r.trimmed ? r.trimmedWeb : r.web);
  d["name"] = lj.job.name;
  d["quality"] = jsonLoads(io::qualityToJson(q, &r.initialQuality, &r.summary, &r.dof, lj.job.name,
                                             r.trimmed ? &r.quality : nullptr));
  d["termination"] = solve::toString(r.summary.termination);
  d["message"] = r.summary.message;
  d["iterations"] = r.summary.iterations;
  d["levels"] = r.levels;
  d["cancelled"] = r.cancelled;
  d["trimmed"] = r.trimmed;
  if (r.trimmed) d["untrimmed"] = webArrays(r.web);
  py::dict t;
  t["load_s"] = lj.loadSeconds;
  t["init_s"] = r.initSeconds;
  t["solve_s"] = r.solveSeconds;
  t["total_s"] = lj.loadSeconds + r.initSeconds + r.solveSeconds;
  d["timings"] = t;
  d["run"] = h;
  return d;
}

// threads: None: every core from the main thread, 1 from any other (a pool of variants
// parallelizes over the variants); n: at most n.
py::dict runPy(const std::string& path, const py::object& text, const py::object& progress,
               const py::object& cancel, const py::object& threads) {
  PythonHooks hooks(progress, cancel);
  auto h = std::make_shared<RunHandle>();
  const auto jobText = textOf(text);
  pipeline::RunControl control = hooks.control();
  if (!threads.is_none()) {
    control.threads = threads.cast<int>();
    if (control.threads < 1)
      throw py::value_error("hexweb.run: threads: expected None or a count >= 1, got " +
                            std::to_string(control.threads));
  } else {
    const py::object threading = py::module_::import("threading");
    control.threads =
        threading.attr("current_thread")().is(threading.attr("main_thread")()) ? 0 : 1;
  }
  if (control.threads == 1) singleThreadedBlas();
  withoutGil(path, [&] {
    h->job = jobText ? pipeline::loadJobText(*jobText, path) : pipeline::loadJob(path);
    h->result = pipeline::runJob(h->job, control);
  });
  hooks.rethrow();
  return runToPython(h);
}

void writeRun(const std::shared_ptr<RunHandle>& h, const std::string& dir) {
  py::gil_scoped_release release;
  pipeline::writeRunOutputs(h->job, h->result, dir);
}

py::dict planarToPython(const pipeline::PlanarResult& r, const std::shared_ptr<PlanarHandle>& h) {
  py::dict d = webArrays(r.web);
  d["name"] = r.planar.name;
  d["quality"] = jsonLoads(r.qualityJson.dump());
  d["constraints"] = jsonLoads(r.constraints.dump());
  d["handle"] = h;
  return d;
}

py::dict planarPy(const std::string& path, const py::object& text) {
  auto h = std::make_shared<PlanarHandle>();
  const auto t = textOf(text);
  withoutGil(path, [&] {
    h->planar = pipeline::planarWeb(t ? io::parsePlanarFile(*t, path) : io::readPlanarFile(path));
  });
  return planarToPython(*h->planar, h);
}

py::dict deformPy(const std::string& path, const py::object& text) {
  auto h = std::make_shared<PlanarHandle>();
  const auto t = textOf(text);
  withoutGil(path, [&] {
    h->deform = pipeline::deformWeb(t ? io::parseDeformFile(*t, path) : io::readDeformFile(path));
  });
  py::dict d = planarToPython(h->deform->result, h);
  d["summary"] = jsonLoads(h->deform->summaryJson.dump());
  return d;
}

void writePlanar(const std::shared_ptr<PlanarHandle>& h, const std::string& dir) {
  py::gil_scoped_release release;
  if (h->deform)
    pipeline::writeDeformOutputs(*h->deform, dir);
  else
    pipeline::writePlanarOutputs(*h->planar, dir);
}

std::shared_ptr<WebHandle> readWeb(const std::string& path) {
  auto h = std::make_shared<WebHandle>();
  py::gil_scoped_release release;
  h->web = io::readWeb(path);
  return h;
}

// The export block of the job text standing for `origin`, else of the job file `origin`, else
// (origin empty) everything with the default profiles.
py::dict exportWeb(const std::shared_ptr<WebHandle>& web, const std::string& dir,
                   const py::object& jobText, const std::string& origin) {
  io::cad::ExportSummary s;
  const auto t = textOf(jobText);
  withoutGil(origin, [&] {
    io::cad::ExportOptions options;
    if (t) {
      options = pipeline::exportOptionsOfJobText(*t, origin);
    } else if (!origin.empty()) {
      options = pipeline::exportOptionsOfJob(origin);
    } else {
      options = io::cad::ExportOptions::all();
      options.file = "export";
    }
    s = pipeline::exportWeb(web->web, options, dir);
  });
  py::dict d;
  d["files"] = s.files;
  d["members"] = s.members;
  d["ribs"] = s.ribs;
  d["strips"] = s.strips;
  d["nodes"] = s.nodes;
  d["sheets"] = s.sheets;
  d["max_straightness_error"] = s.maxStraightnessError;
  d["seconds"] = s.seconds;
  if (s.repetition) {
    d["member_classes"] = s.repetition->members.classes.size();
    d["rib_classes"] = s.repetition->ribs.classes.size();
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "hexweb's pipeline library (use the hexweb package, not this module)";
  pipeline::prepareProcess();  // as the CLI's main: malloc kept for reuse, OCCT quiet on stdout
  static py::exception<io::InputError> inputError(m, "InputError", PyExc_ValueError);
  static py::exception<io::SolveError> solveError(m, "SolveError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InputError& e) {
      PyErr_SetString(inputError.ptr(), e.what());
    } catch (const io::SolveError& e) {
      PyErr_SetString(solveError.ptr(), e.what());
    }
  });
  // pybind11 2.10 looks numpy's C API up in a function-local static on the first array made;
  // done first from two pool threads, one waits for the static with the GIL held while the
  // other imports numpy and waits for the GIL: a deadlock (seen with four variants in a pool).
  // Made here, at import, with the GIL held and no other thread in the module.
  py::module_::import("numpy");
  (void)py::array_t<double>(py::ssize_t(0));
  py::class_<WebHandle, std::shared_ptr<WebHandle>>(m, "Web");
  py::class_<RunHandle, std::shared_ptr<RunHandle>>(m, "Run");
  py::class_<PlanarHandle, std::shared_ptr<PlanarHandle>>(m, "Planar");
  m.def("run", &runPy, py::arg("path"), py::arg("text"), py::arg("progress"), py::arg("cancel"),
        py::arg("threads"));
  m.def("write_run", &writeRun);
  m.def("planar", &planarPy);
  m.def("deform", &deformPy);
  m.def("write_planar", &writePlanar);
  m.def("read_web", &readWeb);
  m.def("export_web", &exportWeb);
  m.def("web_arrays", [](const std::shared_ptr<WebHandle>& w) { return webArrays(w->web); });
}
