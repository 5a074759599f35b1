# Instrumented builds (issue 12), for hexweb's own code; the dependencies stay as Debian ships
# them (their one-time statics are what tests/sanitizers/lsan.supp suppresses).
#   -DHEXWEB_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer (any UB report is fatal);
#                         Run the tests through scripts/sanitize.sh, which sets ASAN_OPTIONS,
#                         UBSAN_OPTIONS and LSAN_OPTIONS (suppressions) for them and their children.
#   -DHEXWEB_FUZZ=ON      the fuzz harnesses as libFuzzer programs (clang only); everything is
#                         built with coverage instrumentation (-fsanitize=fuzzer-no-link).
# scripts/sanitize.sh configures both with clang-14 in build-asan/ and runs the unit, cli and
# fuzz labels.
option(HEXWEB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEXWEB_FUZZ "Build the fuzz harnesses with libFuzzer (clang)" OFF)

if(HEXWEB_SANITIZE)
  set(flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${flags})
  add_link_options(${flags})
endif()
if(HEXWEB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HEXWEB_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14, or see scripts/sanitize.sh")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
