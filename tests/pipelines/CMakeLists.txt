umbi_add_test(test_pipelines SOURCES test_pipelines.cpp LIBS umbi_app)
