# The application: the engine wired to this project's stages (datasets, attacks, pipelines, commands).
add_library(umbi_app STATIC datasets.cpp attack_schema.cpp nodes.cpp distortion.cpp umbilic_nodes.cpp features.cpp watermark_params.cpp watermark.cpp watermark_cho.cpp commands.cpp application.cpp)
target_include_directories(umbi_app PUBLIC ${CMAKE_SOURCE_DIR}/stages ${CMAKE_SOURCE_DIR})
target_compile_definitions(umbi_app PRIVATE UMBI_DEFAULT_DATA_DIR="${UMBI_DEFAULT_DATA_DIR}")
target_link_libraries(umbi_app PUBLIC umbi_engine umbi_mesh umbi_synthetic umbi_attacks umbi_metrics umbi_curvature umbi_umbilics umbi_geodesic umbi_partition umbi_remesh umbi_spectral umbi_watermark umbi_cho PRIVATE umbi_warnings)

add_executable(umbibatch umbibatch_main.cpp)
target_link_libraries(umbibatch PRIVATE umbi_app umbi_warnings)
