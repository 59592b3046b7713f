# engine: generic batch machinery (config, grid, task graph, artefact cache, results, CLI). No geometry.
add_library(umbi_engine STATIC config.cpp params.cpp experiment.cpp csv.cpp runner.cpp tables.cpp cli.cpp merge.cpp regress.cpp report.cpp slurm.cpp)
target_include_directories(umbi_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(umbi_engine PUBLIC yaml-cpp TBB::tbb spdlog::spdlog CLI11::CLI11 PRIVATE umbi_warnings)
