// OCCT's STEP/IGES translators keep their settings in process-wide statics (Interface_Static)
// and are not safe to run from several threads at once: every read (io::readSurface,
// io::readBoundary of CAD files) and every write (io::cad) holds this lock. Jobs in parallel
// threads (the Python module's thread pools) then only wait for each other's file translation.
#pragma once

#include <mutex>

namespace hexweb::io {

std::mutex& occtTranslatorMutex();

}  // namespace hexweb::io
