cmake_minimum_required(VERSION 3.25)
project(thicken VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(THICKEN_BUILD_TESTS "Build the test suite" ON)
option(THICKEN_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(THICKEN_WERROR "Treat warnings in the project's own code as errors" ON)
option(THICKEN_SANITIZE "Build everything with AddressSanitizer and UBSan (scripts/sanitize.sh)" OFF)
option(THICKEN_FUZZ "Build the libFuzzer targets in fuzz/ (clang only, scripts/fuzz.sh)" OFF)
option(THICKEN_PYTHON "Build the Python module (pybind11; python/README.md)" ON)
# The 6x6 kernels use this processor's widest vectors and FMA: 1.1-1.15x on the paper's scene
# (docs/performance.md). OFF for a binary that runs on any x86-64.
option(THICKEN_NATIVE "Compile for the building machine's processor (-march=native)" ON)
if(THICKEN_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native THICKEN_HAS_MARCH_NATIVE)
  if(THICKEN_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  else()
    message(WARNING "THICKEN_NATIVE: ${CMAKE_CXX_COMPILER_ID} does not take -march=native here; "
                    "building portable code")
    set(THICKEN_NATIVE OFF)
  endif()
endif()

# Instrumented builds (docs/reliability.md). Every target is instrumented, so the CLI tests run
# the sanitized `thicken`; -fno-sanitize-recover makes undefined behaviour fail the test (g++'s
# "undefined" leaves out float-cast-overflow, clang's has it), and libstdc++'s assertions catch an
# out-of-range operator[] or front() of an empty container.
if(THICKEN_SANITIZE OR THICKEN_FUZZ)
  set(THICKEN_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow
                              -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${THICKEN_SANITIZER_FLAGS})
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
  add_link_options(${THICKEN_SANITIZER_FLAGS})
endif()
if(THICKEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "THICKEN_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback for libFuzzer in the library too; the targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every dependency comes from a Debian package (scripts/setup.sh installs them).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(tomlplusplus REQUIRED)
# toml++ as the project uses it: Debian's shared library, or in an instrumented build its headers
# alone (TOML_HEADER_ONLY), so that its parser is instrumented too.
add_library(thicken_toml INTERFACE)
if(THICKEN_SANITIZE OR THICKEN_FUZZ)
  get_target_property(TOML_INCLUDE_DIRS tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(thicken_toml SYSTEM INTERFACE ${TOML_INCLUDE_DIRS})
  target_compile_definitions(thicken_toml INTERFACE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(thicken_toml INTERFACE tomlplusplus::tomlplusplus)
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings for the project's own targets only (dependencies are included as SYSTEM).
add_library(thicken_warnings INTERFACE)
target_compile_options(thicken_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)
if(THICKEN_WERROR)
  target_compile_options(thicken_warnings INTERFACE -Werror)
endif()
# g++ 12 warns of uninitialised variables inside its own AVX-512 intrinsics (the `__Y = __Y`
# idiom) wherever Eigen's AVX-512 kernels are inlined into our code.
if(THICKEN_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(thicken_warnings INTERFACE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()

if(THICKEN_BUILD_TESTS)
  enable_testing()  # before examples/, whose drivers the suite runs too
endif()
# The Python module is left out of instrumented builds (the interpreter would need the
# sanitizers' runtime preloaded), and where Debian's pybind11-dev is not installed.
if(THICKEN_PYTHON AND (THICKEN_SANITIZE OR THICKEN_FUZZ))
  set(THICKEN_PYTHON OFF)
endif()
if(THICKEN_PYTHON)
  # Debian's interpreter, whose numpy and pytest come from Debian's packages (another python3 may
  # come first on PATH).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(NOT pybind11_FOUND OR NOT Python3_FOUND)
    message(WARNING "THICKEN_PYTHON: pybind11 or the Python headers not found (Debian: pybind11-dev "
                    "python3-dev); the Python module is not built")
    set(THICKEN_PYTHON OFF)
  endif()
endif()
add_subdirectory(src)
if(THICKEN_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(examples)
if(THICKEN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(THICKEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(THICKEN_FUZZ)
  add_subdirectory(fuzz)
endif()

# A Debian package of what `cmake --install` installs (scripts/package.sh: cpack -G DEB). The
# library is static, so its users need the -dev packages of its dependencies; the command line's
# shared libraries are found by dpkg-shlibdeps.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME thicken)
set(CPACK_PACKAGE_CONTACT "thicken developers <thicken@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Shear rheology of dense non-Brownian suspensions: library, headers, CMake package, CLI, Python")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libsundials-dev, libeigen3-dev, libnanoflann-dev, libtomlplusplus-dev, nlohmann-json3-dev")
if(THICKEN_PYTHON)  # the module is built for this interpreter's ABI only
  set(python_version ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
  math(EXPR python_next "${Python3_VERSION_MINOR} + 1")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3 (>= ${python_version}~), "
         "python3 (<< ${Python3_VERSION_MAJOR}.${python_next}), python3-numpy")
endif()
include(CPack)
