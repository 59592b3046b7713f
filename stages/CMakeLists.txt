# Geometry stages: one folder each, each a static library umbi_<stage> of plain functions.
# The order matters only in that a stage may link the ones listed before it.
set(UMBI_STAGES mesh synthetic attacks metrics curvature umbilics geodesic partition remesh spectral cho watermark)
foreach(stage ${UMBI_STAGES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
# Pipelines wire stages into engine pipelines; the executable lives here because the engine knows no geometry.
add_subdirectory(pipelines)
