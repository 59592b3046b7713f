umbi_add_test(test_engine SOURCES test_config.cpp test_runner.cpp LIBS umbi_engine)
umbi_add_test(test_cli SOURCES test_cli.cpp LIBS umbi_engine)
add_dependencies(test_cli umbibatch)
