find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary: unit tests per layer, physics known answers, regression.
file(GLOB_RECURSE THICKEN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(thicken_tests ${THICKEN_TEST_SOURCES})
target_link_libraries(thicken_tests PRIVATE thicken thicken_warnings GTest::gtest_main SUNDIALS::cvode)
target_include_directories(thicken_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(thicken_tests PRIVATE
  THICKEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" THICKEN_CLI="$<TARGET_FILE:thicken_cli>")
add_dependencies(thicken_tests thicken_cli)
gtest_discover_tests(thicken_tests DISCOVERY_TIMEOUT 60)
