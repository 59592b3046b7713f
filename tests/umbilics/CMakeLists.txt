# Umbilics: exact-tensor ground truth (ellipsoid, torus, height fields), invariants (Poincaré–Hopf on random
# fields, cubic 8.12 vs angular sampling), and the real estimator on ellipsoids.
umbi_add_test(test_umbilics_exact SOURCES test_umbilics_exact.cpp LIBS umbi_umbilics umbi_synthetic)
if(TARGET umbi_curvature AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_umbilics_estimator.cpp)
  umbi_add_test(test_umbilics_estimator SOURCES test_umbilics_estimator.cpp LIBS umbi_umbilics umbi_curvature umbi_synthetic)
endif()
