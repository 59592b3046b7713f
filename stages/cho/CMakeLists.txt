# Blind peer of the comparison: Cho–Prost–Jung 2007 vertex-norm histogram watermark (method I, mean
# modification) and its strength calibration at a target METRO MRMS.
add_library(umbi_cho STATIC cho.cpp)
target_include_directories(umbi_cho PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_cho PUBLIC umbi_mesh umbi_metrics Eigen3::Eigen PRIVATE TBB::tbb umbi_warnings)
