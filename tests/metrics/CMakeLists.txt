umbi_add_test(test_metrics SOURCES test_metrics.cpp LIBS umbi_metrics umbi_synthetic TBB::tbb)
