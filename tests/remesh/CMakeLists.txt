# Regular remeshing of the curved triangles (§8.3.3): accuracy (Hausdorff vs level), merged common sides
# (watertight stitching), reorder invariance through the `reorder` attack, stability under small seed moves.
umbi_add_test(test_remesh SOURCES test_remesh.cpp LIBS umbi_remesh umbi_partition umbi_attacks umbi_metrics umbi_geodesic umbi_synthetic umbi_mesh)
