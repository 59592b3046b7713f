umbi_add_test(test_mesh
  SOURCES test_io_errors.cpp test_io_detect.cpp test_io_roundtrip.cpp test_topology.cpp test_shared_meshes.cpp test_canonical.cpp
  LIBS umbi_mesh)

umbi_add_test(test_fairing SOURCES test_fairing.cpp LIBS umbi_mesh umbi_synthetic umbi_attacks)
