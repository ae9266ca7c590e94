find_package(GTest REQUIRED)
include(GoogleTest)

# The command line with the failure tests' fault hook (THICKEN_FAULT, src/cli/run_command.cpp):
# built for the tests only, never installed, so the shipping `thicken` has no such hook.
file(GLOB THICKEN_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(thicken_cli_test_hooks ${THICKEN_CLI_SOURCES})
set_target_properties(thicken_cli_test_hooks PROPERTIES OUTPUT_NAME thicken-test-hooks)
target_compile_definitions(thicken_cli_test_hooks PRIVATE THICKEN_TEST_HOOKS)
target_link_libraries(thicken_cli_test_hooks PRIVATE thicken thicken_warnings CLI11::CLI11)

# One test binary: unit tests per layer, physics known answers, regression.
file(GLOB_RECURSE THICKEN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(thicken_tests ${THICKEN_TEST_SOURCES})
target_link_libraries(thicken_tests PRIVATE thicken thicken_warnings GTest::gtest_main SUNDIALS::cvode)
target_include_directories(thicken_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(thicken_tests PRIVATE
  THICKEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" THICKEN_CLI="$<TARGET_FILE:thicken_cli>"
  THICKEN_CLI_TEST_HOOKS="$<TARGET_FILE:thicken_cli_test_hooks>")
add_dependencies(thicken_tests thicken_cli thicken_cli_test_hooks)
gtest_discover_tests(thicken_tests DISCOVERY_TIMEOUT 60)
