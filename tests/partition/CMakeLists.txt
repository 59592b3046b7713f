# Geodesic Delaunay partition and regular remeshing (§8.3.2–8.3.3): harmonic maps (analytic plane disk,
# bijectivity on real meshes), Euler counts of curved triangles on genus 0 / 1 / 4, disk patches, full
# coverage, reorder invariance, and remeshing accuracy (Hausdorff) at L = 4.
umbi_add_test(test_partition SOURCES test_partition.cpp LIBS umbi_partition umbi_remesh umbi_metrics umbi_geodesic umbi_synthetic umbi_mesh)
umbi_add_test(test_clipped SOURCES test_clipped.cpp LIBS umbi_partition umbi_remesh umbi_metrics umbi_geodesic umbi_synthetic umbi_attacks umbi_mesh)
