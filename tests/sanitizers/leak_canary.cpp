// The canary of tests/sanitizers/lsan.supp (issue 12): a leak in hexweb's own code must still be
// reported under the suppressions. It leaks a web (Eigen matrices and std::vectors allocated from
// here) and a plain buffer; ctest expects LeakSanitizer's report (PASS_REGULAR_EXPRESSION), so
// a suppression that hid our allocations would fail this test.
#include <cstdio>
#include <vector>

#include "kernel/lattice/web.h"

int main() {
  auto* web = new hexweb::lattice::Web();
  web->V.setRandom(1000, 3);
  auto* buffer = new std::vector<double>(4096, 1.0);
  std::printf("leaked a web of %d vertices and %zu doubles\n", static_cast<int>(web->V.rows()),
              buffer->size());
  web = nullptr;
  buffer = nullptr;
  return 0;
}
