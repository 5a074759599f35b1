# Locates hexweb's dependencies (Debian 12 packages, see scripts/install-deps.sh) and wraps
# the ones without usable CMake targets in hexweb::deps::* interface targets.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# OpenCASCADE: the Debian config accepts no version and never fails for a missing toolkit,
# and its targets carry no include directories.
find_package(OpenCASCADE CONFIG REQUIRED)
set(HEXWEB_OCCT_TOOLKITS TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo
    TKPrim TKBO TKBool TKFillet TKOffset TKMesh TKShHealing TKXSBase TKSTEP TKIGES TKSTL
    TKRWMesh TKLCAF TKCAF TKXCAF TKXDESTEP TKXDEIGES)
foreach(tk IN LISTS HEXWEB_OCCT_TOOLKITS)
  if(NOT TARGET ${tk})
    message(FATAL_ERROR "OpenCASCADE toolkit ${tk} not found: run scripts/install-deps.sh")
  endif()
endforeach()
add_library(hexweb_occt INTERFACE)
target_include_directories(hexweb_occt SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(hexweb_occt INTERFACE ${HEXWEB_OCCT_TOOLKITS})
add_library(hexweb::deps::occt ALIAS hexweb_occt)

# SuiteSparse CHOLMOD has no CMake config on Debian 12.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(hexweb_cholmod INTERFACE)
target_include_directories(hexweb_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hexweb_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
add_library(hexweb::deps::cholmod ALIAS hexweb_cholmod)

# NLopt ships two configs named NLopt; either target will do.
find_package(NLopt CONFIG REQUIRED)
add_library(hexweb_nlopt INTERFACE)
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(hexweb_nlopt INTERFACE NLopt::nlopt_cxx)
elseif(TARGET NLopt::nlopt)
  target_link_libraries(hexweb_nlopt INTERFACE NLopt::nlopt)
else()
  message(FATAL_ERROR "NLopt found but neither NLopt::nlopt_cxx nor NLopt::nlopt exists")
endif()
add_library(hexweb::deps::nlopt ALIAS hexweb_nlopt)

if(HEXWEB_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HEXWEB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Warnings for hexweb's own targets (not for dependencies).
add_library(hexweb_warnings INTERFACE)
target_compile_options(hexweb_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)
