// hexweb::pipeline — what turns input files (or JSON built in memory) into solved webs, their
// quality and their files; the CLI (apps/hexweb), the Python module (apps/python), the
// benchmarks and the tests are thin layers over it (docs/ARCHITECTURE.md, "The pipeline
// library"). Three parts:
//   run.h     the main job: loadJob / loadJobText -> runJob (progress, cancel) -> RunResult
//             (web, quality, d.o.f., timings) -> writeRunOutputs;
//   planar.h  continuous planar webs and their deformation: planarWeb, deformWeb and their
//             output folders;
//   export.h  fabrication data of a web: exportOptionsOfJob, exportWeb.
// Bad input throws io::InputError with the file and the field named, a failed solve
// io::SolveError; nothing is written then.
#pragma once

#include "io/pipeline/export.h"
#include "io/pipeline/planar.h"
#include "io/pipeline/run.h"
