# Umbilical points (§8.2.3–8.2.4): detection, cancellation, Poincaré–Hopf check, multi-scale selection.
# umbilics.cpp needs only a CurvatureField; pipeline.cpp drives the estimator of stages/curvature.
add_library(umbi_umbilics STATIC umbilics.cpp pipeline.cpp)
target_include_directories(umbi_umbilics PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_umbilics PUBLIC umbi_mesh Eigen3::Eigen PRIVATE TBB::tbb umbi_warnings)
if(TARGET umbi_curvature)
  target_link_libraries(umbi_umbilics PUBLIC umbi_curvature)
endif()
