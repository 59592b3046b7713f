#pragma once
// Wall clock and /proc/self memory figures shared by the plain-main benchmark programs.
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

namespace umbi::bench {

inline double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
// CPU seconds of the whole process (all threads): against the wall time, how parallel a phase ran.
inline double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A "VmXXX:" field of /proc/self/status in kB (VmHWM = peak resident, VmRSS = current), −1 if absent.
inline long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::atol(line.c_str() + k.size());
  return -1;
}

// Resets VmHWM to the current RSS, so the next reading is the peak of what follows.
inline void reset_peak() { std::ofstream("/proc/self/clear_refs") << "5"; }

}  // namespace umbi::bench
