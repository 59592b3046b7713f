add_library(umbi_metrics STATIC bvh.cpp metrics.cpp)
target_link_libraries(umbi_metrics PUBLIC umbi_mesh TBB::tbb PRIVATE umbi_warnings)
