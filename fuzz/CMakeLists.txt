# libFuzzer target `scene_fuzzer` (configure with -DDEM_ENABLE_FUZZ=ON and CMAKE_CXX_COMPILER=clang++;
# scripts/fuzz.sh does both). Only the host sources the entry point reaches are compiled, all of
# them instrumented: the parser, the time-step check, the set-up and the tumbler fill. (A source the
# set-up starts to need must be added here: the target is not built by make test.)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DEM_ENABLE_FUZZ needs clang++ (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}. "
                      "Use scripts/fuzz.sh or -DCMAKE_CXX_COMPILER=clang++.")
endif()
set(DEM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                   -fno-omit-frame-pointer -g)
# The scene kinds' key readers and set-ups (src/scene/), the model space the parser checks laws against.
file(GLOB DEM_FUZZ_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/scene/*.cpp)
add_executable(scene_fuzzer scene_fuzzer.cpp ${DEM_FUZZ_SCENE_SOURCES}
               ${CMAKE_SOURCE_DIR}/src/scene.cpp ${CMAKE_SOURCE_DIR}/src/timestep.cpp
               ${CMAKE_SOURCE_DIR}/src/setup_scene.cpp ${CMAKE_SOURCE_DIR}/src/insertion.cpp
               ${CMAKE_SOURCE_DIR}/src/model/model_space.cpp ${CMAKE_SOURCE_DIR}/src/relax_overlaps.cpp
               ${CMAKE_SOURCE_DIR}/src/io/lammps_data.cpp ${CMAKE_SOURCE_DIR}/src/analysis/probe.cpp
               ${CMAKE_SOURCE_DIR}/src/output/series.cpp)
target_include_directories(scene_fuzzer PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include
                                                ${CMAKE_SOURCE_DIR}/src)
target_compile_options(scene_fuzzer PRIVATE ${DEM_FUZZ_FLAGS})
target_link_options(scene_fuzzer PRIVATE ${DEM_FUZZ_FLAGS})
target_link_libraries(scene_fuzzer PRIVATE Kokkos::kokkos PkgConfig::TOMLPP)
if(DEM_PRECISION STREQUAL "float")
  target_compile_definitions(scene_fuzzer PRIVATE DEM_SINGLE_PRECISION)
endif()
