# The Python module `dem` (issue 15): the extension dem._dem (pybind11 from Debian, linking the same
# dem_core as the CLI) and the pure-Python package python/dem/, assembled in <build>/python/dem/ so
# that PYTHONPATH=<build>/python imports this build. Tests: python/tests/ (pytest), one ctest each.
find_package(pybind11 2.6 CONFIG REQUIRED)
pybind11_add_module(dem_python MODULE src/module.cpp src/engine.cpp)
set_target_properties(dem_python PROPERTIES OUTPUT_NAME _dem
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/dem)
target_link_libraries(dem_python PRIVATE dem::core)
target_include_directories(dem_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

file(GLOB DEM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.py)
set(DEM_PY_COPIES "")
foreach(f ${DEM_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/dem/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_BINARY_DIR}/python/dem/${name}
                     DEPENDS ${f})
  list(APPEND DEM_PY_COPIES ${CMAKE_BINARY_DIR}/python/dem/${name})
endforeach()
add_custom_target(dem_python_files ALL DEPENDS ${DEM_PY_COPIES})
add_dependencies(dem_python dem_python_files)

if(DEM_ENABLE_TESTS)
  # pytest exits 5 when it collects no tests: ctest counts any non-zero exit as a failure.
  file(GLOB DEM_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${DEM_PY_TESTS})
    get_filename_component(name ${t} NAME_WE)
    string(REPLACE "test_" "" short ${name})
    add_test(NAME python.${short}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${short} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEM_CLI=$<TARGET_FILE:dem>;DEM_SOURCE_DIR=${CMAKE_SOURCE_DIR};OMP_PROC_BIND=false;OMP_WAIT_POLICY=passive")
  endforeach()
endif()
