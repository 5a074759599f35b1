"""hexweb: functional webs for freeform architecture (Deng, Pottmann, Wallner, SGP 2011).

The same pipeline as the ``hexweb`` command line, from Python::

    import hexweb
    r = hexweb.run("models/jobs/fig06_planar_web.json", progress=print)
    print(r.quality["figures"], r.verdict)
    r.write("out/fig06")                      # web.json, quality.json, report.html, ...
    hexweb.export(r, "out/fig06-cad")         # web.step, web.igs, layout, cut list, nodes

Jobs, planar and deform files are given as a path or as a dict (the JSON of the file; relative
paths in a dict are resolved against ``base_dir``, the current folder by default). Bad input
raises :class:`InputError` (a ``ValueError``) with the CLI's message naming the file and the
field; a failed solve raises :class:`SolveError`. Solves release the GIL, so variants run in
parallel in a thread pool; Ctrl-C (KeyboardInterrupt) stops a solve after its iteration.
"""

import json
import os
import pathlib

from . import _core
from ._core import InputError, SolveError

__all__ = ["run", "planar", "deform", "export", "read_web", "RunResult", "PlanarResult",
           "Web", "InputError", "SolveError"]
__version__ = "0.1.0"


def _plain(value):
    """json.dumps default: numpy scalars and arrays, paths."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError("%s is not JSON serializable" % type(value).__name__)


def _source(item, what, base_dir):
    """(path, text): a file is read by the pipeline (text None), a dict is serialized."""
    if isinstance(item, (str, os.PathLike)):
        return os.fspath(item), None
    if isinstance(item, dict):
        base = pathlib.Path(base_dir) if base_dir is not None else pathlib.Path.cwd()
        return str(base / ("<%s>" % what)), json.dumps(item, default=_plain)
    raise TypeError("hexweb: expected a %s as a path or a dict, got %s"
                    % (what, type(item).__name__))


class Web:
    """A discrete web: ``vertices`` (n, 3), ``triangles`` (m, 3), ``ij`` (n, 2) lattice
    coordinates, ``polylines`` (three lists, one per family, of vertex-index arrays) and
    ``units``."""

    def __init__(self, d):
        for key in ("vertices", "triangles", "ij", "polylines", "units"):
            setattr(self, key, d[key])
        self._web = d["web"]

    def __repr__(self):
        return "<hexweb.Web %d vertices, %d triangles, %s polylines>" % (
            len(self.vertices), len(self.triangles),
            "+".join(str(len(f)) for f in self.polylines))


class RunResult(Web):
    """What ``hexweb run`` computes: the optimized web (trimmed to the boundary curve when the
    job trims; ``untrimmed`` then holds the web reaching past it), ``quality`` (the content of
    quality.json: the Fig. 11 figures, the solver summary, the d.o.f. count), ``verdict`` (the
    Fig. 4 triviality test), ``termination``, ``message``, ``iterations``, ``cancelled`` and
    ``timings`` (seconds: load, init, solve, total)."""

    def __init__(self, d):
        super().__init__(d)
        for key in ("name", "quality", "termination", "message", "iterations", "levels",
                    "cancelled", "trimmed"):
            setattr(self, key, d[key])
        self.verdict = self.quality.get("triviality")
        self.untrimmed = Web(d["untrimmed"]) if d["trimmed"] else None
        self.timings = d["timings"]
        self._run = d["run"]

    @property
    def figures(self):
        """{figure: relative value} of the Fig. 11 figures that apply."""
        return {k: v["relative"] for k, v in self.quality.get("figures", {}).items()
                if isinstance(v, dict) and v.get("relative") is not None}

    def write(self, folder):
        """Writes what ``hexweb run JOB -o folder`` writes (all or nothing)."""
        _core.write_run(self._run, os.fspath(folder))

    def __repr__(self):
        return "<hexweb.RunResult %r: %d vertices, %s after %d iterations>" % (
            self.name, len(self.vertices), self.termination, self.iterations)


class PlanarResult(Web):
    """A continuous planar web sampled (``hexweb planar``) or deformed (``hexweb deform``):
    the web, ``quality`` (quality.json: planarity per family and ``verdict``, the Fig. 4
    triviality test), ``constraints`` (constraints.json: Prop. 3 / Cor. 4) and, for a
    deformation, ``summary`` (summary.json)."""

    def __init__(self, d):
        super().__init__(d)
        for key in ("name", "quality", "constraints"):
            setattr(self, key, d[key])
        self.verdict = self.quality.get("triviality")
        self.summary = d.get("summary")
        self._handle = d["handle"]

    def write(self, folder):
        """Writes what ``hexweb planar`` (or ``hexweb deform``) writes into folder."""
        _core.write_planar(self._handle, os.fspath(folder))

    def __repr__(self):
        return "<hexweb.PlanarResult %r: %d vertices>" % (self.name, len(self.vertices))


def run(job, progress=None, cancel=None, base_dir=None, threads=None):
    """Runs a job (a hexweb-job/1 file or dict) as ``hexweb run`` does and returns a RunResult.

    progress: called after every iteration with a dict (iteration, energy, terms, mu,
    accepted, elapsed_s); returning False stops the solve. cancel: an object with ``is_set()``
    (a threading.Event) read after every iteration. A stopped solve returns its web so far with
    ``cancelled`` True; an exception raised by progress (KeyboardInterrupt included) stops the
    solve and is raised again. threads: how many threads the solve's parallel loops use; by
    default every core when called from the main thread and 1 from any other (variants in a
    thread pool then run side by side instead of waiting for each other).
    """
    path, text = _source(job, "job", base_dir)
    return RunResult(_core.run(path, text, progress, cancel, threads))


def planar(web, base_dir=None):
    """Samples a continuous planar web (a hexweb-planar/1 file or dict), as ``hexweb planar``."""
    path, text = _source(web, "planar web", base_dir)
    return PlanarResult(_core.planar(path, text))


def deform(file, base_dir=None):
    """Solves a deformation (a hexweb-deform/1 file or dict), as ``hexweb deform``."""
    path, text = _source(file, "deformation", base_dir)
    return PlanarResult(_core.deform(path, text))


def read_web(path):
    """A web.json (hexweb-web/1) as a Web."""
    return Web(_core.web_arrays(_core.read_web(os.fspath(path))))


def export(web, folder, options=None, base_dir=None):
    """Writes fabrication data of a web (a Web or result, or a web.json path) into folder, as
    ``hexweb export`` does: web.step, web.igs, layout.step/.svg, cutlist.csv, nodes.csv.

    options: None (everything, default profiles), a dict (an "export" block, io/README.md), or
    a job file (its "export" block). Returns a summary dict (files, members, ribs, ...).
    """
    if isinstance(web, (str, os.PathLike)):
        handle = _core.read_web(os.fspath(web))
    elif isinstance(web, Web):
        handle = web._web
    else:
        raise TypeError("hexweb.export: expected a Web, a result or a web.json path, got %s"
                        % type(web).__name__)
    if options is None:
        return _core.export_web(handle, os.fspath(folder), None, "")
    if isinstance(options, dict):
        path, text = _source({"format": "hexweb-job/1", "export": options}, "export options",
                             base_dir)
        return _core.export_web(handle, os.fspath(folder), text, path)
    if isinstance(options, (str, os.PathLike)):
        return _core.export_web(handle, os.fspath(folder), None, os.fspath(options))
    raise TypeError("hexweb.export: options: expected None, a dict or a job file path, got %s"
                    % type(options).__name__)
