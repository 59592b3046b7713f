# The whole blind scheme on real meshes: embed and blind detect from scratch, seconds, peak memory, BER, and
# where the mark is lost (own lattice / same parameterization / same seeds / blind).
umbi_add_bench(bench_watermark SOURCES bench_watermark.cpp LIBS umbi_watermark umbi_mesh TBB::tbb)
target_include_directories(bench_watermark PRIVATE ${CMAKE_SOURCE_DIR})
