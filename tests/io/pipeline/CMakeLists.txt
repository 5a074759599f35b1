# The pipeline library without the command line (label unit): trimming, nested iteration,
# jobs from memory, progress and cancel.
hexweb_add_test(test_pipeline SOURCES run_test.cpp LIBS hexweb::pipeline nlohmann_json::nlohmann_json)
# The CLI against the library (label cli): same files from bundled jobs, planar and deform files.
add_executable(hexweb-pipeline-run pipeline_run.cpp)
target_link_libraries(hexweb-pipeline-run PRIVATE hexweb::pipeline hexweb_warnings)
add_test(NAME pipeline_same_outputs
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/same_outputs.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:hexweb> $<TARGET_FILE:hexweb-pipeline-run>
                 ${CMAKE_CURRENT_BINARY_DIR}/same_outputs)
if(HEXWEB_SANITIZE)
  set_tests_properties(pipeline_same_outputs PROPERTIES LABELS cli TIMEOUT 1800)
else()
  set_tests_properties(pipeline_same_outputs PROPERTIES LABELS cli TIMEOUT 300)
endif()
