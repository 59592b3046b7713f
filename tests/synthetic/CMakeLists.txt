umbi_add_test(test_synthetic SOURCES test_synthetic.cpp LIBS umbi_synthetic)
