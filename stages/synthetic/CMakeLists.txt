add_library(umbi_synthetic STATIC synthetic.cpp)
target_link_libraries(umbi_synthetic PUBLIC umbi_mesh PRIVATE umbi_warnings)
