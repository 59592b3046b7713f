# Fast multi-scale curvature vs the naive per-scale reference (one process, both timed, ratio printed).
add_library(umbi_curvature_naive STATIC naive_curvature.cpp)
target_include_directories(umbi_curvature_naive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(umbi_curvature_naive PUBLIC umbi_curvature TBB::tbb PRIVATE umbi_warnings)
umbi_add_bench(bench_curvature SOURCES bench_curvature.cpp LIBS umbi_curvature_naive umbi_curvature umbi_mesh)
