# The whole blind scheme on real meshes: embed and blind detect from scratch, seconds, peak memory, BER.
umbi_add_bench(bench_watermark SOURCES bench_watermark.cpp LIBS umbi_watermark umbi_mesh TBB::tbb)
target_include_directories(bench_watermark PRIVATE ${CMAKE_SOURCE_DIR})
# Synchronisation under a small change of the surface (the mark, or noise): seed motion, patches found again,
# and the relative change of each band's height coefficients.
umbi_add_bench(study_sync SOURCES study_sync.cpp LIBS umbi_watermark umbi_attacks umbi_mesh TBB::tbb)
target_include_directories(study_sync PRIVATE ${CMAKE_SOURCE_DIR})
# Per-patch re-alignment of the detector's lattices by a payload-blind criterion (mean |soft|).
umbi_add_bench(study_align SOURCES study_align.cpp LIBS umbi_watermark umbi_attacks umbi_mesh TBB::tbb)
target_include_directories(study_align PRIVATE ${CMAKE_SOURCE_DIR})
# Stability of the watermark's seeds (the detector's selection) under re-sampling and mild attacks, unmarked.
umbi_add_bench(study_seeds SOURCES study_seeds.cpp LIBS umbi_watermark umbi_attacks umbi_mesh TBB::tbb)
target_include_directories(study_seeds PRIVATE ${CMAKE_SOURCE_DIR})
# An embedder that also writes into the patches the detector finds after an anticipated perturbation, tested
# against held-out attacks (feasibility study).
umbi_add_bench(study_anticipate SOURCES study_anticipate.cpp LIBS umbi_watermark umbi_attacks umbi_mesh TBB::tbb)
target_include_directories(study_anticipate PRIVATE ${CMAKE_SOURCE_DIR})
# Per disk of an attacked mesh: matched to the marked mesh's disk of the nearest seed, both agreements and BERs.
umbi_add_bench(study_match SOURCES study_match.cpp LIBS umbi_watermark umbi_mesh TBB::tbb)
target_include_directories(study_match PRIVATE ${CMAKE_SOURCE_DIR})
