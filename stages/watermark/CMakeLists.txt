# The whole blind scheme on one mesh: umbilics → partition → remesh → spectral triplets → transfer (§8.2–8.4).
add_library(umbi_watermark STATIC watermark.cpp height.cpp disks.cpp)
target_include_directories(umbi_watermark PUBLIC ${CMAKE_SOURCE_DIR}/stages)
target_link_libraries(umbi_watermark PUBLIC umbi_spectral umbi_remesh umbi_partition umbi_umbilics umbi_attacks umbi_metrics umbi_mesh TBB::tbb
                      PRIVATE umbi_warnings)
