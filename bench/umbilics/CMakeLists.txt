# Umbilics end to end: ellipsoid ground truth (2.5k–40k, noise), per-scale tables on real meshes beside the
# literal per-triangle detector of the chapter (naive_umbilics.cpp), speed/memory, repeatability (Fig 8.14).
if(TARGET umbi_curvature AND TARGET umbi_synthetic AND TARGET umbi_attacks)
  umbi_add_bench(bench_umbilics SOURCES bench_umbilics.cpp naive_umbilics.cpp
                 LIBS umbi_umbilics umbi_curvature umbi_synthetic umbi_attacks umbi_mesh TBB::tbb)
endif()
# Selection tuning: repeatability of the selected set under moderate attacks, per SelectOptions variant.
if(TARGET umbi_curvature AND TARGET umbi_synthetic AND TARGET umbi_attacks)
  umbi_add_bench(tune_selection SOURCES tune_selection.cpp
                 LIBS umbi_umbilics umbi_curvature umbi_synthetic umbi_attacks umbi_mesh TBB::tbb)
endif()
