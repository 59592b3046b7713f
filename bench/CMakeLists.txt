# Benchmarks: bench/<workload>/ holds the fast and the naive reference, run in one process.
function(umbi_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark umbi_warnings)
  target_compile_definitions(${name} PRIVATE UMBI_DEFAULT_DATA_DIR="${UMBI_DEFAULT_DATA_DIR}"
                                             UMBI_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data/meshes")
endfunction()
foreach(area engine_stages curvature umbilics partition spectral cho watermark)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
