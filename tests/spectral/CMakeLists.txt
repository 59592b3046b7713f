umbi_add_test(test_spectral SOURCES test_basis.cpp test_embed.cpp test_payload.cpp LIBS umbi_spectral umbi_remesh umbi_mesh)
