# The job pipeline through hexweb_app (label unit): trimming and nested iteration.
hexweb_add_test(test_run_job SOURCES run_job_test.cpp
                LIBS hexweb_app nlohmann_json::nlohmann_json)
