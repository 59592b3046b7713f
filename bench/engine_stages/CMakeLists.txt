# Throughput of the engine's stages on one 35–50k-vertex mesh: load, every attack, the METRO distance and
# the BVH it rests on, in vertices/s (figures for the README). Timing only; nothing here asserts.
umbi_add_bench(bench_engine_stages SOURCES bench_engine_stages.cpp LIBS umbi_mesh umbi_attacks umbi_metrics umbi_synthetic)
