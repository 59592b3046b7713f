# Cho–Prost–Jung method I: embed beside its literal reference (naive_cho.cpp), detect, calibration, and the BER
# under the benchmark attacks at the calibrated MRMS (bench_cho attacks).
if(TARGET umbi_attacks)
  umbi_add_bench(bench_cho SOURCES bench_cho.cpp naive_cho.cpp LIBS umbi_cho umbi_attacks umbi_metrics umbi_mesh TBB::tbb)
endif()
