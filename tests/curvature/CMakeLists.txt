umbi_add_test(test_curvature SOURCES test_core.cpp test_accuracy.cpp LIBS umbi_curvature umbi_synthetic)
