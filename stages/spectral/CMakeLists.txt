# Spectral triplet watermark of one regularly remeshed patch (§8.4): shared Laplacian basis, embed / read / vote.
add_library(umbi_spectral STATIC spectral.cpp)
target_include_directories(umbi_spectral PUBLIC ${CMAKE_SOURCE_DIR}/stages)
# Spectra 1.0 is header-only (/usr/include/Spectra).
target_link_libraries(umbi_spectral PUBLIC umbi_mesh umbi_remesh Eigen3::Eigen PRIVATE umbi_warnings)
