find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(dem_tests ${DEM_TEST_SOURCES} main.cpp)
target_link_libraries(dem_tests PRIVATE dem::core GTest::gtest)
target_compile_definitions(dem_tests PRIVATE DEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             DEM_BINARY="$<TARGET_FILE:dem>")
add_dependencies(dem_tests dem)
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false")

# The tumbler reproduction study in quick mode (bench/science/tumbler_study.py): every case runs a few
# hundredths of a revolution and the table and figures are written; a smoke test, not the science.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME science.tumbler_study_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/science/tumbler_study.py --quick --fresh
                   --dem $<TARGET_FILE:dem> --figure $<TARGET_FILE:dem_figure>
                   --runs ${CMAKE_CURRENT_BINARY_DIR}/science_quick --out ${CMAKE_CURRENT_BINARY_DIR}/science_quick/results)
  set_tests_properties(science.tumbler_study_quick PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 900)
  # The shear-cell study in quick mode (bench/science/shear_study.py): every case 0.05 s of shearing; fails
  # when a run fails, a pair is missing from the table or a figure is missing.
  add_test(NAME science.shear_study_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/science/shear_study.py --quick --fresh
                   --dem $<TARGET_FILE:dem> --figure $<TARGET_FILE:dem_figure>
                   --runs ${CMAKE_CURRENT_BINARY_DIR}/shear_quick --out ${CMAKE_CURRENT_BINARY_DIR}/shear_quick/results)
  set_tests_properties(science.shear_study_quick PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 900)
endif()
