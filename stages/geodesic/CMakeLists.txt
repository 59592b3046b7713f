# Wavefronts, approximate geodesic distance and the geodesic Voronoi diagram (§8.3.1, first half of §8.3.2).
add_library(umbi_geodesic STATIC geodesic.cpp)
target_include_directories(umbi_geodesic PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_geodesic PUBLIC umbi_mesh Eigen3::Eigen PRIVATE umbi_warnings)
