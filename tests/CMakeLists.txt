find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(dem_tests ${DEM_TEST_SOURCES} main.cpp)
target_link_libraries(dem_tests PRIVATE dem::core GTest::gtest)
target_compile_definitions(dem_tests PRIVATE DEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             DEM_BINARY="$<TARGET_FILE:dem>")
# The tests run the dem binary (DEM_BINARY): linking dem_tests waits for it, compiling its objects
# does not (add_dependencies would hold every test object back until dem is linked, which put the
# library's biggest file and the tests' unity batches one after the other on CI's 2 cores).
set_property(TARGET dem_tests APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:dem>)
# The test files share their template instantiations (Simulation<Exec, Model>, the kernels): compiled
# in two batches (one per core on CI's 2) they are instantiated twice instead of once per file.
# Measured (Serial-only preset, ninja -j2, dem_tests after dem_core): 183 s wall / 325 s CPU file by
# file, 92 s / 150 s in two batches. DEM_UNITY_TESTS=OFF compiles file by file (a clearer first error
# while writing a test; every file has its own namespace so that both ways compile).
option(DEM_UNITY_TESTS "Compile the test files in unity batches (faster CI builds)" ON)
if(DEM_UNITY_TESTS)
  set_target_properties(dem_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH
                                             UNITY_BUILD_BATCH_SIZE 15)
  # It defines DEM_FUZZ_THROW_ON_VIOLATION before its first include.
  set_source_files_properties(test_fuzz_smoke.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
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
  # A study's run carried between machines (bench/science/run_state.py): stopped by SIGTERM, saved,
  # restored into an empty runs directory and resumed, it must end byte for byte as the uninterrupted run.
  add_test(NAME science.run_state_roundtrip
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/science/check_run_state.py
                   --dem $<TARGET_FILE:dem> --work ${CMAKE_CURRENT_BINARY_DIR}/run_state_roundtrip)
  set_tests_properties(science.run_state_roundtrip PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 300)
  # The MPI scaling benchmark (bench/mpi/scaling.py) in quick mode: it runs, the runs agree bit for
  # bit, the table is printed. Where the build has MPI and mpirun is installed.
  find_program(DEM_MPIRUN mpirun)
  if(DEM_ENABLE_MPI AND DEM_MPIRUN)
    add_test(NAME bench.mpi_scaling_quick
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/mpi/scaling.py --quick --dem $<TARGET_FILE:dem>
                     --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_scaling_quick)
    set_tests_properties(bench.mpi_scaling_quick PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 300)
  endif()
  # The shear-cell study in quick mode (bench/science/shear_study.py): every case 0.05 s of shearing; fails
  # when a run fails, a pair is missing from the table or a figure is missing.
  add_test(NAME science.shear_study_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/science/shear_study.py --quick --fresh
                   --dem $<TARGET_FILE:dem> --figure $<TARGET_FILE:dem_figure>
                   --runs ${CMAKE_CURRENT_BINARY_DIR}/shear_quick --out ${CMAKE_CURRENT_BINARY_DIR}/shear_quick/results)
  set_tests_properties(science.shear_study_quick PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 900)
  # The poured-heap study in quick mode (bench/science/heap_repose.py): 240 spheres poured in 3 batches,
  # mu_r 0 and 0.4 for both rolling laws (a few seconds); fails when a run fails, an angle is missing or
  # a figure is missing. A smoke test, not the science.
  add_test(NAME science.heap_repose_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/science/heap_repose.py --quick --fresh
                   --dem $<TARGET_FILE:dem> --figure $<TARGET_FILE:dem_figure>
                   --runs ${CMAKE_CURRENT_BINARY_DIR}/heap_quick --out ${CMAKE_CURRENT_BINARY_DIR}/heap_quick/results)
  set_tests_properties(science.heap_repose_quick PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 300)
  # The stationary accuracy study in quick mode (bench/accuracy/stationary_study.py, issue 14): a 3 cm
  # drum, 2 seeds, one setting per knob, a few hundredths of a revolution; fails when a run fails or
  # a table row, the README table or a picture is missing. A smoke test, not the study.
  add_test(NAME science.accuracy_stationary_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/accuracy/stationary_study.py --quick --fresh
                   --dem $<TARGET_FILE:dem> --dem-float ${CMAKE_BINARY_DIR}/no-float-build
                   --runs ${CMAKE_CURRENT_BINARY_DIR}/accuracy_quick)
  set_tests_properties(science.accuracy_stationary_quick PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false" TIMEOUT 600)
endif()

# ParaView reads the XDMF output (issue 15): a 0.002-revolution tumbler rendered off screen by
# tools/render_paraview.py under pvpython; the PNG must have the requested size and both species'
# colours. Skipped (exit 77) when pvpython is not installed (Debian package python3-paraview).
add_test(NAME paraview.render
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_render_test.sh $<TARGET_FILE:dem>
                 ${CMAKE_CURRENT_BINARY_DIR}/paraview_render)
set_tests_properties(paraview.render PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "OMP_PROC_BIND=false")
