# Small drivers built on the library, each with its scene files.
# Each prints a table; the test suite runs them (a non-zero exit is a failure).
foreach(driver squeeze_flow/squeeze_flow flow_curve/flow_curve accuracy_study/compare_integrators)
  get_filename_component(name ${driver} NAME)
  add_executable(${name} ${driver}.cpp)
  target_link_libraries(${name} PRIVATE thicken thicken_warnings SUNDIALS::cvode)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  if(THICKEN_BUILD_TESTS)
    # A fresh output directory each time: the drivers, as thicken, never overwrite results.
    set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}_runs)
    add_test(NAME example.${name}
             COMMAND sh -c "rm -rf '${out}' && '$<TARGET_FILE:${name}>' '${out}'")
    # The flow curve takes 13 s here and 3-4 min under AddressSanitizer on a loaded machine,
    # near the suite's 300 s (scripts/sanitize.sh): the drivers get more.
    set_tests_properties(example.${name} PROPERTIES TIMEOUT 900)
  endif()
endforeach()
