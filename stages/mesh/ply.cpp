#include "mesh/ply.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace umbi {

RGB colormap_diverging(double t) {
  if (!std::isfinite(t)) t = 0.5;
  t = std::clamp(t, 0.0, 1.0);
  // blue (0) → white (0.5) → red (1)
  const double lo[3] = {59, 76, 192}, mid[3] = {221, 221, 221}, hi[3] = {180, 4, 38};
  RGB c{};
  for (int k = 0; k < 3; ++k) {
    const double v = t < 0.5 ? lo[k] + (mid[k] - lo[k]) * (t / 0.5) : mid[k] + (hi[k] - mid[k]) * ((t - 0.5) / 0.5);
    c[k] = static_cast<unsigned char>(std::lround(v));
  }
  return c;
}

RGB colormap_category(int id) {
  static const RGB table[12] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                {188, 189, 34},  {23, 190, 207}, {174, 199, 232}, {255, 187, 120}};
  if (id < 0) return {40, 40, 40};
  // Beyond the table, vary brightness so neighbouring ids stay distinguishable.
  RGB c = table[id % 12];
  const int shade = (id / 12) % 3;
  for (auto& ch : c) ch = static_cast<unsigned char>(std::clamp(static_cast<int>(ch) - 40 * shade + 20 * (shade == 2), 0, 255));
  return c;
}

namespace {
std::ofstream open_out(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}
template <class T>
void put(std::ofstream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
}  // namespace

void write_ply(const std::string& path, const Mesh& m, const std::vector<RGB>& vc, const std::vector<RGB>& fc) {
  if (!vc.empty() && vc.size() != m.nv()) throw std::invalid_argument("write_ply: one colour per vertex expected");
  if (!fc.empty() && fc.size() != m.nf()) throw std::invalid_argument("write_ply: one colour per face expected");
  auto out = open_out(path);
  out << "ply\nformat binary_little_endian 1.0\ncomment umbibatch\n";
  out << "element vertex " << m.nv() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (!vc.empty()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << m.nf() << "\nproperty list uchar int vertex_indices\n";
  if (!fc.empty()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "end_header\n";
  for (std::size_t i = 0; i < m.nv(); ++i) {
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(m.V[i][k]));
    if (!vc.empty()) out.write(reinterpret_cast<const char*>(vc[i].data()), 3);
  }
  for (std::size_t f = 0; f < m.nf(); ++f) {
    put(out, static_cast<unsigned char>(3));
    for (int k = 0; k < 3; ++k) put(out, static_cast<int>(m.F[f][k]));
    if (!fc.empty()) out.write(reinterpret_cast<const char*>(fc[f].data()), 3);
  }
  if (!out) throw std::runtime_error("write failed: " + path);
}

void write_points_ply(const std::string& path, const std::vector<Vec3>& pts, const std::vector<RGB>& colors) {
  write_edges_ply(path, pts, {}, colors);
}

void write_edges_ply(const std::string& path, const std::vector<Vec3>& pts, const std::vector<std::array<int, 2>>& edges,
                     const std::vector<RGB>& colors) {
  if (!colors.empty() && colors.size() != pts.size()) throw std::invalid_argument("write_edges_ply: one colour per point");
  auto out = open_out(path);
  out << "ply\nformat binary_little_endian 1.0\ncomment umbibatch\n";
  out << "element vertex " << pts.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (!colors.empty()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!edges.empty()) out << "element edge " << edges.size() << "\nproperty int vertex1\nproperty int vertex2\n";
  out << "end_header\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(pts[i][k]));
    if (!colors.empty()) out.write(reinterpret_cast<const char*>(colors[i].data()), 3);
  }
  for (const auto& e : edges) {
    put(out, e[0]);
    put(out, e[1]);
  }
  if (!out) throw std::runtime_error("write failed: " + path);
}

}  // namespace umbi
