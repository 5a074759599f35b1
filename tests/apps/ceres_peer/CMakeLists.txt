# hexweb-ceres-peer, the Ceres build of the job's functional (apps/bench/ceres_peer.cpp): its
# Jacobians by central differences, its energy against closed forms and against hexweb's own
# terms, its solves checked by `hexweb check` (label cli). With the benchmarks built but no Ceres
# (Debian libceres-dev) the test is skipped, saying so (exit 77), and fails under
# HEXWEB_REQUIRE_TEST_TOOLS (scripts/test.sh, CI); without the benchmarks (the sanitizer build)
# there is no peer to test.
if(TARGET hexweb-ceres-peer)
  add_test(NAME ceres_peer
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ceres_peer_test.py
                   $<TARGET_FILE:hexweb> $<TARGET_FILE:hexweb-ceres-peer>
                   ${PROJECT_SOURCE_DIR}/models/surfaces/fig07_boundary.json)
  set_tests_properties(ceres_peer PROPERTIES LABELS cli TIMEOUT 600)
elseif(HEXWEB_BUILD_BENCHMARKS)
  add_test(NAME ceres_peer
           COMMAND sh -c "echo 'SKIPPED: Ceres Solver not found at configure time (Debian libceres-dev)'; [ -n \"$HEXWEB_REQUIRE_TEST_TOOLS\" ] && exit 1; exit 77")
  set_tests_properties(ceres_peer PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()
