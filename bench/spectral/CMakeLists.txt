# Spectral basis solvers (dense vs Spectra) and per-patch embed + read with the cached basis vs recomputing it.
umbi_add_bench(bench_spectral SOURCES bench_spectral.cpp LIBS umbi_spectral umbi_remesh umbi_mesh)
