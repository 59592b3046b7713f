# umbibatch — blind watermarking of 3D meshes re-synchronised by umbilical points.
#
# Options worth knowing:
#   -DUMBI_SANITIZE=address|undefined|thread   build everything with that sanitizer
#   -DUMBI_BUILD_TESTS=OFF / -DUMBI_BUILD_BENCH=OFF   skip the test or benchmark targets
#   -DCMAKE_BUILD_TYPE=Release (default) | RelWithDebInfo | Debug
cmake_minimum_required(VERSION 3.25)
project(umbibatch LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(UMBI_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UMBI_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(UMBI_SANITIZE "" CACHE STRING "Sanitizer to build with (address, undefined, thread)")

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(spectra REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings and sanitizers live on one INTERFACE target every project target links.
add_library(umbi_warnings INTERFACE)
target_compile_options(umbi_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter
  # GCC 12 false positives inside libstdc++ (std::variant, std::string), see GCC bugs 105329 / 107138.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>
  # Designated initializers leave defaulted members out on purpose (NodeDecl{.name = ..., .run = ...}).
  -Wno-missing-field-initializers)
if(UMBI_SANITIZE)
  target_compile_options(umbi_warnings INTERFACE -fsanitize=${UMBI_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(umbi_warnings INTERFACE -fsanitize=${UMBI_SANITIZE})
endif()

# Where the setup script puts the default data (CGAL's CC0 meshes); searched after --data-root / UMBI_DATA.
set(UMBI_DEFAULT_DATA_DIR "${CMAKE_SOURCE_DIR}/data/meshes")

add_subdirectory(engine)
add_subdirectory(stages)

if(UMBI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(UMBI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
