# The Python package `thicken` (python/thicken/) with its compiled core `_thicken`, assembled in
# ${build}/python/thicken: PYTHONPATH=${build}/python makes `import thicken` work.
pybind11_add_module(_thicken MODULE src/module.cpp)
target_link_libraries(_thicken PRIVATE thicken_pic thicken_warnings thicken_toml)
set(THICKEN_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/thicken)
set_target_properties(_thicken PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${THICKEN_PYTHON_DIR})
file(GLOB THICKEN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/thicken/*.py)
foreach(source ${THICKEN_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${THICKEN_PYTHON_DIR}/${name} COPYONLY)
endforeach()

if(THICKEN_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;THICKEN_CLI=$<TARGET_FILE:thicken_cli>;THICKEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)

  # The Python example: a fresh output directory each time (runs never overwrite results).
  set(out ${PROJECT_BINARY_DIR}/examples/python_flow_curve_runs)
  add_test(NAME example.python_flow_curve
           COMMAND sh -c "rm -rf '${out}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/examples/python/flow_curve.py' '${out}'")
  set_tests_properties(example.python_flow_curve PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python" TIMEOUT 300)
endif()

# Installed where Debian's /usr/bin/python3 finds packages under /usr (the .deb's prefix);
# under another prefix, PYTHONPATH=PREFIX/lib/python3/dist-packages.
set(THICKEN_PYTHON_INSTALL_DIR lib/python3/dist-packages/thicken)
install(TARGETS _thicken LIBRARY DESTINATION ${THICKEN_PYTHON_INSTALL_DIR})
install(FILES ${THICKEN_PYTHON_SOURCES} DESTINATION ${THICKEN_PYTHON_INSTALL_DIR})
