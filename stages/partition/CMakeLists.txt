# Geodesic Delaunay partition into curved triangles and harmonic disk maps (§8.3.2–8.3.3).
add_library(umbi_partition STATIC partition.cpp harmonic.cpp)
target_include_directories(umbi_partition PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_partition PUBLIC umbi_geodesic umbi_mesh Eigen3::Eigen TBB::tbb PRIVATE umbi_warnings)
