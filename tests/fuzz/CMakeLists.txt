# Fuzzing (issue 12), label `fuzz`.
#
# 1. The CLI-level mutation test: damaged copies of the bundled references and jobs through
#    `hexweb run`; every outcome exit 0, or exit 2/3 with a message. 300 cases here (about 45 s);
#    a longer run: tests/fuzz/cli_mutation.py build/bin/hexweb --cases 10000.
# 2. A harness per reader of outside data (harness/fuzz_*.cpp, LLVMFuzzerTestOneInput): job, web,
#    planar + deform, sweep, Fig. 11 manifest, boundary curve JSON, OBJ, STL, PLY, STEP, IGES.
#    With -DHEXWEB_FUZZ=ON (clang) they are libFuzzer programs; otherwise replay_main.cpp drives
#    them (seeds, then random mutations), so every build runs them. ctest runs each for a
#    bounded number of executions from its seed corpus (harness/corpus/<name> and bundled models).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_mutation
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_mutation.py
                   $<TARGET_FILE:hexweb> --cases 300 --seed 1)
else()  # registered all the same: ctest reports it as skipped, with the reason
  add_test(NAME cli_mutation COMMAND sh -c "echo 'SKIPPED cli_mutation.py: no python3'; exit 77")
endif()
set_tests_properties(cli_mutation PROPERTIES LABELS fuzz TIMEOUT 1800 SKIP_RETURN_CODE 77)

set(models ${PROJECT_SOURCE_DIR}/models)
# name | source | definitions | runs in ctest | seed files from models/ (the committed
# corpus/<name> folder is added when it exists)
set(HEXWEB_FUZZ_JSON_RUNS 20000 CACHE STRING "Executions per JSON fuzz harness in ctest")
set(HEXWEB_FUZZ_MESH_RUNS 4000 CACHE STRING "Executions per mesh fuzz harness in ctest")
set(HEXWEB_FUZZ_CAD_RUNS 300 CACHE STRING "Executions per STEP/IGES fuzz harness in ctest")
function(hexweb_fuzz_harness name source extension runs)
  add_executable(fuzz_${name} harness/${source})
  if(NOT HEXWEB_FUZZ)
    target_sources(fuzz_${name} PRIVATE harness/replay_main.cpp)
  else()
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE hexweb::io hexweb_warnings)
  target_compile_definitions(fuzz_${name} PRIVATE HEXWEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  HEXWEB_FUZZ_EXTENSION="${extension}")
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${seeds} ${work})
  foreach(f IN LISTS ARGN)
    configure_file(${models}/${f} ${seeds}/ COPYONLY)
  endforeach()
  set(dirs ${work} ${seeds})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/harness/corpus/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/harness/corpus/${name})
  endif()
  add_test(NAME fuzz_${name}
           COMMAND fuzz_${name} -runs=${runs} -seed=1 -max_total_time=240 -timeout=30
                   -rss_limit_mb=4096 -artifact_prefix=${work}/ ${dirs})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

file(GLOB job_seeds RELATIVE ${models} ${models}/jobs/*.json)
file(GLOB planar_seeds RELATIVE ${models} ${models}/planar/*.json)
file(GLOB sweep_seeds RELATIVE ${models} ${models}/sweeps/*.json)
hexweb_fuzz_harness(job fuzz_job.cpp "" ${HEXWEB_FUZZ_JSON_RUNS} ${job_seeds})
hexweb_fuzz_harness(web fuzz_web.cpp "" ${HEXWEB_FUZZ_JSON_RUNS})
hexweb_fuzz_harness(planar fuzz_planar.cpp "" ${HEXWEB_FUZZ_JSON_RUNS} ${planar_seeds})
hexweb_fuzz_harness(sweep fuzz_sweep.cpp "" ${HEXWEB_FUZZ_JSON_RUNS} ${sweep_seeds})
hexweb_fuzz_harness(fig11 fuzz_fig11.cpp "" ${HEXWEB_FUZZ_JSON_RUNS} fig11.json)
hexweb_fuzz_harness(boundary fuzz_reference.cpp .json ${HEXWEB_FUZZ_JSON_RUNS}
                    surfaces/fig07_boundary.json)
hexweb_fuzz_harness(obj fuzz_reference.cpp .obj ${HEXWEB_FUZZ_MESH_RUNS} surfaces/saddle.obj)
hexweb_fuzz_harness(stl fuzz_reference.cpp .stl ${HEXWEB_FUZZ_MESH_RUNS})
hexweb_fuzz_harness(ply fuzz_reference.cpp .ply ${HEXWEB_FUZZ_MESH_RUNS} surfaces/hill.ply)
hexweb_fuzz_harness(step fuzz_reference.cpp .step ${HEXWEB_FUZZ_CAD_RUNS} surfaces/tower_top.step)
hexweb_fuzz_harness(iges fuzz_reference.cpp .igs ${HEXWEB_FUZZ_CAD_RUNS} surfaces/dome.igs)
