umbi_add_test(test_cho SOURCES test_cho.cpp LIBS umbi_cho umbi_metrics umbi_synthetic umbi_mesh TBB::tbb)
