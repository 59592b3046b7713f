add_library(umbi_mesh STATIC mesh.cpp topology.cpp openmesh_bridge.cpp ply.cpp io.cpp fairing.cpp)
target_include_directories(umbi_mesh PUBLIC ${CMAKE_SOURCE_DIR}/stages ${CMAKE_SOURCE_DIR})
target_link_libraries(umbi_mesh PUBLIC Eigen3::Eigen OpenMeshCore OpenMeshTools PRIVATE umbi_warnings)
