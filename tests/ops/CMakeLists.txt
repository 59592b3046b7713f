# Operations: merge of shards, regression against a baseline, report figures, cost model and Slurm scripts.
umbi_add_test(test_ops SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_ops.cpp LIBS umbi_engine)
umbi_add_test(test_ops_real SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_ops_real.cpp LIBS umbi_app)
add_dependencies(test_ops_real umbibatch)
target_compile_definitions(test_ops_real PRIVATE UMBI_SLURM_CLUSTER="${CMAKE_SOURCE_DIR}/tools/slurm/cluster.sh")
