# hexweb::pipeline — job -> problem -> solve -> quality -> files, for the CLI, the Python module,
# the benchmarks and the tests (io/pipeline/pipeline.h). Includes io/ and kernel/, never apps/.
add_library(hexweb_pipeline STATIC run.cpp planar.cpp export.cpp)
add_library(hexweb::pipeline ALIAS hexweb_pipeline)
target_include_directories(hexweb_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hexweb_pipeline PUBLIC hexweb::io hexweb::kernel PRIVATE TBB::tbb hexweb_warnings)
