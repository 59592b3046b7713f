# Normal-cycle curvature tensor (eq. 8.4) at several scales, and its filtering (eq. 8.16).
add_library(umbi_curvature STATIC curvature.cpp)
target_include_directories(umbi_curvature PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_curvature PUBLIC umbi_mesh Eigen3::Eigen TBB::tbb PRIVATE umbi_warnings)
