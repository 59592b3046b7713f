umbi_add_test(test_attacks SOURCES test_attacks.cpp LIBS umbi_attacks umbi_synthetic umbi_mesh)
