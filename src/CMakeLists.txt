include(GNUInstallDirs)

# The library: every .cpp below src/ except the command-line front end.
file(GLOB_RECURSE THICKEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER THICKEN_SOURCES EXCLUDE REGEX "/src/cli/")

# The default scene is a TOML file compiled into the library (io/default_scene.cpp).
set(THICKEN_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/examples/default/scene.toml)
file(READ ${THICKEN_DEFAULT_SCENE} THICKEN_DEFAULT_SCENE_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/io/default_scene.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scene.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${THICKEN_DEFAULT_SCENE})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/core/version.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp @ONLY)

add_library(thicken STATIC ${THICKEN_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scene.cpp
                           ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
target_include_directories(thicken PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# A static library: its private dependencies are linked by its users too, so the installed
# package finds them (cmake/thickenConfig.cmake.in).
target_link_libraries(thicken
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:thicken_warnings> SUNDIALS::cvode nanoflann::nanoflann thicken_toml)

# The same library as position-independent code, for the Python module (a shared object): a
# second build of the sources, so that the command line keeps its non-PIC code.
if(THICKEN_PYTHON)
  add_library(thicken_pic STATIC ${THICKEN_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scene.cpp
                                 ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
  set_target_properties(thicken_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # The library's own calls are not interposed (it is linked into one module): the compiler
  # inlines as in the non-PIC build, so that both give the same numbers.
  target_compile_options(thicken_pic PRIVATE -fno-semantic-interposition)
  target_include_directories(thicken_pic PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(thicken_pic
    PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
    PRIVATE thicken_warnings SUNDIALS::cvode nanoflann::nanoflann thicken_toml)
endif()

file(GLOB THICKEN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(thicken_cli ${THICKEN_CLI_SOURCES})
set_target_properties(thicken_cli PROPERTIES OUTPUT_NAME thicken RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(thicken_cli PRIVATE thicken thicken_warnings CLI11::CLI11)

# `cmake --install`: the library, its headers, the command line and a CMake package, so that
# find_package(thicken) and target_link_libraries(app thicken::thicken) work (examples/consumer).
include(CMakePackageConfigHelpers)
install(TARGETS thicken thicken_toml EXPORT thickenTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS thicken_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/thicken DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(THICKEN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/thicken)
install(EXPORT thickenTargets NAMESPACE thicken:: DESTINATION ${THICKEN_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/thickenConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/thickenConfig.cmake
                              INSTALL_DESTINATION ${THICKEN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/thickenConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/thickenConfig.cmake ${PROJECT_BINARY_DIR}/thickenConfigVersion.cmake
        DESTINATION ${THICKEN_CMAKE_DIR})
