# Regular remeshing of the curved triangles through their harmonic parameterizations (§8.3.3).
add_library(umbi_remesh STATIC remesh.cpp)
target_include_directories(umbi_remesh PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_remesh PUBLIC umbi_partition umbi_metrics umbi_mesh TBB::tbb PRIVATE umbi_warnings)
