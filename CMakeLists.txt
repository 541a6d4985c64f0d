cmake_minimum_required(VERSION 3.20)
project(dem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DEM_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(DEM_ENABLE_BENCH "Build the Google Benchmark suite" ON)
option(DEM_SERIAL_DISPATCH "Compile the scene drivers for Kokkos::Serial when Kokkos also has OpenMP. OFF (the asan and float presets) leaves out a second copy of every driver; the Serial-only build and the OpenMP build still run everything on Serial" ON)
option(DEM_DRY_ONLY "Compile only the dry contact models (for the cohesion cost comparison)" OFF)
option(DEM_ENABLE_FUZZ "Build the libFuzzer scene-parser target (needs clang; see scripts/fuzz.sh)" OFF)
option(DEM_NATIVE "Compile for this machine's CPU (-march=native): the vectorised pair pass uses its widest vectors (AVX-512 here). OFF for binaries that must run on other x86-64 CPUs" ON)
option(DEM_ENABLE_PYTHON "Build the Python module dem (python/; pybind11, NumPy)" ON)
option(DEM_ENABLE_MPI "Run tumbler and box scenes on several processes under mpirun (Open MPI; src/parallel/). The same binary runs on one process without mpirun" OFF)
set(DEM_PRECISION "double" CACHE STRING "Working precision of forces and velocities: double or float")
set_property(CACHE DEM_PRECISION PROPERTY STRINGS double float)

find_package(Kokkos REQUIRED)
# Debian's interpreter (its python3-numpy, -h5py, -pytest) even where another python3 comes first on
# PATH; -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# -fno-math-errno lets sqrt vectorise without changing IEEE results (unlike -ffast-math).
# -fno-trapping-math: the engine never enables floating-point traps nor reads the exception
# flags (non-finite values are found by explicit guards), so comparisons and divisions may be
# if-converted; results are unchanged, and the branch-free laws of the pair pass vectorise.
# -ffp-contract=off: no fused multiply-adds chosen by the compiler, so that a result does not
# depend on where code was inlined or whether a loop was vectorised: the vectorised pair pass is
# bit for bit the reference laws (tests/test_fast_path.cpp), and a dry scene is bit for bit the
# same with a cohesive model that has nothing wet (with -march=native, contraction differs between
# the two instantiations).
add_compile_options(-Wall -Wextra -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(DEM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native DEM_COMPILER_HAS_MARCH_NATIVE)
  if(DEM_COMPILER_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
# `omp simd` loops (DEM_SIMD in kernels/forces.hpp) vectorise in every build, Serial-only included.
add_compile_options(-fopenmp-simd)
add_compile_definitions(DEM_OPENMP_SIMD)

file(GLOB DEM_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cpp)
file(GLOB DEM_SRC_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/src/*/*.cpp)
list(FILTER DEM_SRC_SOURCES EXCLUDE REGEX ".*/src/main\\.cpp$")
# The drivers' two files take most of the library's compile time: listed first, they start first
# (ninja starts ready jobs in the order of the build file), beside the many small ones.
list(FILTER DEM_SRC_SOURCES EXCLUDE REGEX ".*/src/run_(openmp|serial|threads)\\.cpp$")
list(PREPEND DEM_SRC_SOURCES ${CMAKE_SOURCE_DIR}/src/run_openmp.cpp ${CMAKE_SOURCE_DIR}/src/run_threads.cpp
                             ${CMAKE_SOURCE_DIR}/src/run_serial.cpp)

add_library(dem_core ${DEM_SRC_SOURCES} ${DEM_KERNEL_SOURCES})
add_library(dem::core ALIAS dem_core)
target_include_directories(dem_core PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}
                                           ${CMAKE_SOURCE_DIR}/src ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem_core PUBLIC Kokkos::kokkos Eigen3::Eigen ${HDF5_C_LIBRARIES}
                                      nlohmann_json::nlohmann_json CLI11::CLI11
                                      PkgConfig::TOMLPP PkgConfig::CAIRO)
if(DEM_ENABLE_PYTHON)
  # The extension module is a shared object that links this library.
  set_target_properties(dem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
if(DEM_PRECISION STREQUAL "float")
  target_compile_definitions(dem_core PUBLIC DEM_SINGLE_PRECISION)
endif()
target_compile_definitions(dem_core PUBLIC DEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The accuracy study's table (bench/accuracy/stationary_study.py writes it), compiled into the binary
# so that every summary.json says what its accuracy settings were measured to cost
# (src/analysis/accuracy_report.hpp). Rewritten only when the JSON changes; a change re-runs CMake.
set(DEM_ACCURACY_TABLE ${CMAKE_SOURCE_DIR}/docs/accuracy/stationary/expected_error.json)
if(EXISTS ${DEM_ACCURACY_TABLE})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEM_ACCURACY_TABLE})
  file(READ ${DEM_ACCURACY_TABLE} DEM_ACCURACY_JSON)
else()  # re-run CMake when the study first writes it (the folder's time stamp changes)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/docs/accuracy)
  set(DEM_ACCURACY_JSON "{}")
endif()
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/accuracy_table.inc
     CONTENT "R\"dem_json(@DEM_ACCURACY_JSON@)dem_json\"\n" @ONLY)
target_include_directories(dem_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
if(DEM_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(dem_core PUBLIC MPI::MPI_C)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/parallel/mpi_comm.cpp PROPERTIES COMPILE_DEFINITIONS DEM_HAVE_MPI)
endif()
if(NOT DEM_SERIAL_DISPATCH)
  target_compile_definitions(dem_core PUBLIC DEM_NO_SERIAL_DISPATCH)
endif()
if(DEM_DRY_ONLY)
  target_compile_definitions(dem_core PUBLIC DEM_DRY_ONLY)
endif()

add_executable(dem src/main.cpp)
target_link_libraries(dem PRIVATE dem::core)
# The studies' figure tool (bench/science/): curves from CSV columns and PNG montages.
add_executable(dem_figure tools/dem_figure.cpp)
target_link_libraries(dem_figure PRIVATE dem::core)

if(DEM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEM_ENABLE_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
  add_subdirectory(python)
endif()
if(DEM_ENABLE_BENCH)
  add_subdirectory(bench)
endif()
if(DEM_ENABLE_FUZZ)
  add_subdirectory(fuzz)
endif()
