# The whole blind scheme on one mesh (§8.4): transfer of the lattice displacement to the original vertices
# (Fig. 8.13), blind round trip from scratch, invariance to RST and vertex order, wrong key, unmarked mesh.
umbi_add_test(test_watermark SOURCES test_watermark.cpp LIBS umbi_watermark umbi_attacks umbi_geodesic umbi_synthetic umbi_mesh)
# The triplet rule with cells, the guard window, a guarded embedding on one lattice, the weighted vote.
umbi_add_test(test_height SOURCES test_height.cpp LIBS umbi_watermark umbi_mesh)
# The geodesic disks: Zernike analysis / synthesis, rotation invariance, a marked grid, the conformal cap.
umbi_add_test(test_disks SOURCES test_disks.cpp LIBS umbi_watermark umbi_geodesic umbi_synthetic umbi_mesh)
