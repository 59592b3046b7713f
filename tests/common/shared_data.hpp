#pragma once
// Test helper: path of a mesh of the shared collection (../shared/data/meshes, passed by CMake as
// UMBI_TEST_SHARED_DATA), or "" when the collection or the file is absent, so that a test can GTEST_SKIP.
#include <filesystem>
#include <string>

namespace umbi::testing {

inline std::string shared_mesh(const std::string& name) {
#ifdef UMBI_TEST_SHARED_DATA
  const std::string p = std::string(UMBI_TEST_SHARED_DATA) + "/" + name;
  if (std::filesystem::exists(p)) return p;
#endif
  return {};
}

}  // namespace umbi::testing
