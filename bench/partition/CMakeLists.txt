# Geodesic fronts and Voronoi partition (§8.3.1) on horse / igea beside the Dijkstra-on-edges baseline and the
# chapter's literal bottleneck front, with seconds, peak memory and the fast/baseline ratio; n log n scaling.
if(TARGET umbi_geodesic AND TARGET umbi_synthetic)
  umbi_add_bench(bench_geodesic SOURCES bench_geodesic.cpp LIBS umbi_geodesic umbi_synthetic umbi_mesh)
endif()
if(TARGET umbi_partition AND TARGET umbi_remesh)
  umbi_add_bench(bench_partition SOURCES bench_partition.cpp LIBS umbi_partition umbi_remesh umbi_geodesic umbi_mesh)
endif()
if(TARGET umbi_partition AND TARGET umbi_remesh)
  umbi_add_bench(study_remesh SOURCES study_remesh.cpp LIBS umbi_partition umbi_remesh umbi_metrics umbi_geodesic umbi_mesh)
endif()
