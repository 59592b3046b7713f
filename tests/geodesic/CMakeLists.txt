# Geodesic fronts (§8.3.1): accuracy against closed forms and sampling independence (test_geodesic_accuracy);
# Voronoi invariants, reorder invariance, coverage on real meshes, validation (test_geodesic_voronoi).
umbi_add_test(test_geodesic_accuracy SOURCES test_accuracy.cpp LIBS umbi_geodesic umbi_synthetic umbi_mesh)
umbi_add_test(test_geodesic_voronoi SOURCES test_voronoi.cpp LIBS umbi_geodesic umbi_synthetic umbi_mesh)
