include(GoogleTest)
# The shared mesh collection for the tests: the first UMBI_DATA entry holding SOURCES.md at configure time,
# else ../shared/data/meshes beside the checkout (CI's layout). Tests that need it skip when it is missing.
set(UMBI_TEST_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data/meshes")
if(DEFINED ENV{UMBI_DATA})
  string(REPLACE ":" ";" _umbi_roots "$ENV{UMBI_DATA}")
  foreach(_root ${_umbi_roots})
    if(EXISTS "${_root}/SOURCES.md")
      set(UMBI_TEST_SHARED_DATA "${_root}")
      break()
    endif()
  endforeach()
endif()
# umbi_add_test(name SOURCES a.cpp b.cpp LIBS lib...) — one gtest executable, cases discovered for CTest.
function(umbi_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main umbi_warnings)
  target_compile_definitions(${name} PRIVATE UMBI_TEST_SHARED_DATA="${UMBI_TEST_SHARED_DATA}"
                                             UMBI_BINARY="$<TARGET_FILE:umbibatch>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
foreach(area engine mesh synthetic attacks metrics curvature umbilics geodesic partition remesh spectral cho watermark pipelines ops)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
# Every shipped config passes the strict intake (an unread or misspelt key is an error with line:col), so none
# a user starts from fails at its first line after a parameter is renamed. No data needed: `validate` only
# builds the grid.
file(GLOB _umbi_configs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/configs/*.yaml")
foreach(_cfg ${_umbi_configs})
  get_filename_component(_name ${_cfg} NAME_WE)
  add_test(NAME ShippedConfig.${_name} COMMAND umbibatch validate ${_cfg})
endforeach()
