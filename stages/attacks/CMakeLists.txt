# Watermarking-benchmark attacks (noise, smoothing, decimation, subdivision, rst, cropping, quantization, reorder).
add_library(umbi_attacks STATIC attacks.cpp remeshing.cpp)
target_include_directories(umbi_attacks PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_attacks PUBLIC umbi_mesh Eigen3::Eigen PRIVATE OpenMeshCore OpenMeshTools umbi_warnings)
