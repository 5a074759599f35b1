#!/bin/sh
# ctest's command for a Node test file: run_node_test.sh NODE FILE.mjs, NODE being the node that
# CMake found (empty or ...-NOTFOUND when it found none: then node on PATH); HEXWEB_NODE in the
# environment overrides it. Without node it prints why and exits 77, which ctest reports as
# skipped (SKIP_RETURN_CODE 77); with HEXWEB_REQUIRE_TEST_TOOLS set (scripts/test.sh, CI) it
# fails instead. scripts/install-deps.sh installs node, so CI runs the test.
node=${HEXWEB_NODE:-$1}
case "$node" in "" | *-NOTFOUND) node=node ;; esac
if ! command -v "$node" >/dev/null 2>&1; then
  echo "SKIPPED $(basename "$2"): node not found ($node; apt-get install nodejs, scripts/install-deps.sh)"
  [ -n "$HEXWEB_REQUIRE_TEST_TOOLS" ] && exit 1  # scripts/test.sh (CI): a missing tool fails
  exit 77
fi
exec "$node" --test-reporter=spec "$2"
