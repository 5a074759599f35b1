# In the sanitizer build only: the canary of lsan.supp (a leak of ours must be reported).
if(HEXWEB_SANITIZE)
  add_executable(leak_canary leak_canary.cpp)
  target_link_libraries(leak_canary PRIVATE hexweb::kernel)
  add_test(NAME leak_canary COMMAND leak_canary)
  set_tests_properties(leak_canary PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "LeakSanitizer: detected memory leaks")
endif()
