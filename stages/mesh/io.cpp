#include "mesh/io.hpp"

#include "mesh/ply.hpp"
#include "mesh/topology.hpp"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/IOInstances.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numeric>
#include <sstream>
#include <string_view>

// Why OFF and OBJ are parsed here rather than by OpenMesh 9.0 (checked on this machine):
//  * its OFF/OBJ/PLY readers store coordinates as float, so a double-precision round trip cannot be exact;
//  * on a "nan" coordinate, garbage bytes or a truncated OFF its stream-based reader returns success with
//    uninitialised vertices and faces (indices like 32538), and it does not check face indices;
//  * its OBJ reader silently drops a vertex line it cannot parse ("v nan 0 0"), shifting every later index,
//    and silently drops faces with fewer than 3 or repeated vertices.
// PLY (binary layouts, property lists) and STL (binary/ASCII, vertex welding) stay with OpenMesh, read
// into a raw polygon soup through a recording BaseImporter, with our own header checks around them.

namespace umbi {
namespace {

// The file's content before any interpretation: polygons as listed, vertex positions as listed.
struct Soup {
  std::vector<Vec3> V;
  std::vector<int> idx;              // polygon vertex indices, concatenated (0-based)
  std::vector<std::size_t> off{0};   // polygon p is idx[off[p] .. off[p+1])
  std::vector<std::size_t> line;     // source line of polygon p (0 when the format has no lines)
  std::size_t reader_dropped = 0;    // faces the (OpenMesh) reader discarded itself (STL degenerate)
  std::vector<std::string> warnings;

  std::size_t num_polygons() const { return off.size() - 1; }
  void end_polygon(std::size_t at_line) {
    off.push_back(idx.size());
    line.push_back(at_line);
  }
};

[[noreturn]] void fail(const std::string& path, const std::string& reason) { throw MeshLoadError(path, reason); }

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string extension_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  return lower(e);
}

// A token clipped and made printable, for quoting file content in a message.
std::string quote(std::string_view s) {
  std::string q;
  for (char c : s.substr(0, 24)) q += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) ? '?' : c;
  if (s.size() > 24) q += "...";
  return "'" + q + "'";
}

std::string at_line(std::size_t l) { return l ? " (line " + std::to_string(l) + ")" : std::string(); }

const char* nonfinite_name(double x) { return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"); }

void check_exists(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) fail(path, "cannot open file: no such file");
  if (std::filesystem::is_directory(st)) fail(path, "cannot open file: it is a directory");
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, std::string("cannot open file: ") + std::strerror(errno));
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, "cannot determine the file size");
  std::string buf(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(buf.data(), size)) fail(path, "read error");
  return buf;
}

// ---------------------------------------------------------------------------------------------------------
// Text scanning shared by OFF and OBJ.

// Garbage (random or binary bytes) in a text format shows up as control bytes; reject it before parsing so
// the message says what is wrong instead of some later token being "not a number".
// Offset of the first byte that cannot occur in a text file, or npos.
std::size_t first_binary_byte(std::string_view buf) {
  for (std::size_t i = 0; i < buf.size(); ++i) {
    const auto c = static_cast<unsigned char>(buf[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f) return i;
  }
  return std::string_view::npos;
}

void check_text(const std::string& path, std::string_view buf, const char* fmt) {
  const std::size_t i = first_binary_byte(buf);
  if (i == std::string_view::npos) return;
  char msg[160];
  std::snprintf(msg, sizeof msg, "not a text %s file: binary byte 0x%02x at offset %zu (garbage or binary data)", fmt,
                static_cast<unsigned>(static_cast<unsigned char>(buf[i])), i);
  fail(path, msg);
}

class LineReader {
 public:
  explicit LineReader(std::string_view buf) : buf_(buf) {
    if (buf_.substr(0, 3) == "\xEF\xBB\xBF") buf_.remove_prefix(3);  // UTF-8 byte-order mark
  }
  // Next line with '#' comments and trailing CR stripped; false at end of input.
  bool next(std::string_view& line) {
    if (pos_ >= buf_.size()) return false;
    std::size_t end = buf_.find('\n', pos_);
    if (end == std::string_view::npos) end = buf_.size();
    line = buf_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++lineno_;
    if (const auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    return true;
  }
  // Next line holding at least one token, split into tokens.
  bool next_tokens(std::vector<std::string_view>& tok) {
    std::string_view line;
    while (next(line)) {
      split(line, tok);
      if (!tok.empty()) return true;
    }
    return false;
  }
  std::size_t line_number() const { return lineno_; }

  static void split(std::string_view line, std::vector<std::string_view>& tok) {
    tok.clear();
    std::size_t i = 0;
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    while (i < line.size()) {
      while (i < line.size() && space(line[i])) ++i;
      const std::size_t b = i;
      while (i < line.size() && !space(line[i])) ++i;
      if (i > b) tok.push_back(line.substr(b, i - b));
    }
  }

 private:
  std::string_view buf_;
  std::size_t pos_ = 0, lineno_ = 0;
};

// Whole-token parses (std::from_chars: locale-independent, exact round trip of shortest decimal output).
bool parse_double(std::string_view t, double& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}
bool parse_long(std::string_view t, long& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// Reads three coordinates from tok[first..]; fails naming the vertex and line.
Vec3 parse_point(const std::string& path, const std::vector<std::string_view>& tok, std::size_t first, std::size_t vertex,
                 std::size_t line) {
  if (tok.size() < first + 3)
    fail(path, "vertex " + std::to_string(vertex) + at_line(line) + ": expected 3 coordinates, found " +
                   std::to_string(tok.size() - first));
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    if (!parse_double(tok[first + k], p[k]))
      fail(path, "vertex " + std::to_string(vertex) + at_line(line) + ": " + quote(tok[first + k]) +
                     " is not a number (or is out of the double range)");
    if (!std::isfinite(p[k]))
      fail(path, "vertex " + std::to_string(vertex) + at_line(line) + " has a non-finite coordinate (" +
                     nonfinite_name(p[k]) + ")");
  }
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// OFF: "[ST][C][N]OFF", then "nv nf [ne]", nv vertex lines (x y z, extra columns such as colours ignored),
// nf face lines "n i0 .. i(n-1)" (extra columns ignored). '#' starts a comment.

Soup read_off(const std::string& path, std::string_view buf) {
  check_text(path, buf, "OFF");
  LineReader lr(buf);
  std::vector<std::string_view> tok;
  if (!lr.next_tokens(tok)) fail(path, "file holds no OFF header (only blanks or comments)");
  std::string_view kw = tok[0];
  std::string_view k = kw;
  if (k.substr(0, 2) == "ST") k.remove_prefix(2);
  if (!k.empty() && k[0] == 'C') k.remove_prefix(1);
  if (!k.empty() && k[0] == 'N') k.remove_prefix(1);
  if (!k.empty() && (k[0] == '4' || k[0] == 'n') && k.substr(1) == "OFF")
    fail(path, "unsupported OFF variant " + quote(kw) + " (only 3D OFF is read)");
  if (k != "OFF") fail(path, "not an OFF file: it starts with " + quote(kw) + " instead of OFF");
  std::size_t first = 1;
  if (tok.size() > 1 && tok[1] == "BINARY") fail(path, "binary OFF is not supported (convert to ASCII OFF or PLY)");
  if (tok.size() <= 1) {  // counts on the next line
    if (!lr.next_tokens(tok)) fail(path, "truncated: the OFF header has no vertex/face counts");
    first = 0;
  }
  if (tok.size() < first + 2) fail(path, "OFF header" + at_line(lr.line_number()) + ": expected 'nv nf ne' counts");
  long nv = 0, nf = 0;
  if (!parse_long(tok[first], nv) || !parse_long(tok[first + 1], nf) || nv < 0 || nf < 0 || nv > INT32_MAX ||
      nf > INT32_MAX)
    fail(path, "OFF header" + at_line(lr.line_number()) + ": counts " + quote(tok[first]) + " " + quote(tok[first + 1]) +
                   " are not valid vertex/face counts");
  Soup s;
  // A vertex line takes at least 6 bytes: a lying header cannot make us allocate more than the file.
  s.V.reserve(std::min(static_cast<std::size_t>(nv), buf.size() / 6));
  for (long i = 0; i < nv; ++i) {
    if (!lr.next_tokens(tok))
      fail(path, "truncated: header announces " + std::to_string(nv) + " vertices, file ends after " + std::to_string(i));
    s.V.push_back(parse_point(path, tok, 0, static_cast<std::size_t>(i), lr.line_number()));
  }
  for (long f = 0; f < nf; ++f) {
    if (!lr.next_tokens(tok))
      fail(path, "truncated: header announces " + std::to_string(nf) + " faces, file ends after " + std::to_string(f));
    const std::size_t ln = lr.line_number();
    long n = 0;
    if (!parse_long(tok[0], n))
      fail(path, "face " + std::to_string(f) + at_line(ln) + ": expected a vertex count, found " + quote(tok[0]) +
                     " (does the header announce too few vertices?)");
    if (n < 0) fail(path, "face " + std::to_string(f) + at_line(ln) + ": negative vertex count " + std::to_string(n));
    if (static_cast<long>(tok.size()) < 1 + n)
      fail(path, "face " + std::to_string(f) + at_line(ln) + ": announces " + std::to_string(n) + " vertices but lists " +
                     std::to_string(tok.size() - 1));
    for (long j = 0; j < n; ++j) {
      long v = 0;
      if (!parse_long(tok[1 + j], v) || v < INT32_MIN || v > INT32_MAX)
        fail(path, "face " + std::to_string(f) + at_line(ln) + ": " + quote(tok[1 + j]) + " is not a vertex index");
      if (v < 0 || v >= nv)
        fail(path, "face " + std::to_string(f) + at_line(ln) + ": vertex index " + std::to_string(v) +
                       " out of range (the file has " + std::to_string(nv) + " vertices)");
      s.idx.push_back(static_cast<int>(v));
    }
    s.end_polygon(ln);
  }
  if (lr.next_tokens(tok))
    fail(path, "header lies: it announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, but more data follows at line " + std::to_string(lr.line_number()));
  return s;
}

// ---------------------------------------------------------------------------------------------------------
// OBJ: "v x y z [w]" and "f a[/t][/n] ..." (1-based, negative = relative to the vertices so far); texture
// coordinates, normals, groups, materials are ignored; lines/points are ignored with a warning.

Soup read_obj(const std::string& path, std::string_view buf) {
  check_text(path, buf, "OBJ");
  LineReader lr(buf);
  std::vector<std::string_view> tok;
  Soup s;
  std::vector<std::size_t> pending;  // polygons with positive indices, checked once the vertex count is known
  std::size_t lines_points = 0, unknown = 0, unknown_line = 0, weighted = 0;
  std::string unknown_kw;
  std::string_view line;
  while (lr.next(line)) {
    LineReader::split(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    const std::size_t ln = lr.line_number();
    if (kw == "v") {
      s.V.push_back(parse_point(path, tok, 1, s.V.size(), ln));
      double w = 1.0;
      if (tok.size() == 5 && parse_double(tok[4], w) && w != 1.0) ++weighted;
    } else if (kw == "f") {
      if (tok.size() < 4)
        fail(path, "face " + std::to_string(s.num_polygons()) + at_line(ln) + " has " + std::to_string(tok.size() - 1) +
                       " vertices; a face needs at least 3");
      for (std::size_t j = 1; j < tok.size(); ++j) {
        const std::string_view t = tok[j].substr(0, tok[j].find('/'));
        long v = 0;
        if (!parse_long(t, v) || v < INT32_MIN || v > INT32_MAX)
          fail(path, "face " + std::to_string(s.num_polygons()) + at_line(ln) + ": " + quote(tok[j]) +
                         " is not a vertex reference");
        if (v == 0)
          fail(path, "face " + std::to_string(s.num_polygons()) + at_line(ln) +
                         ": vertex index 0 is invalid (OBJ indices start at 1)");
        const long i = v > 0 ? v - 1 : static_cast<long>(s.V.size()) + v;
        if (i < 0)
          fail(path, "face " + std::to_string(s.num_polygons()) + at_line(ln) + ": relative vertex index " +
                         std::to_string(v) + " out of range (only " + std::to_string(s.V.size()) +
                         " vertices defined so far)");
        s.idx.push_back(static_cast<int>(i));
      }
      s.end_polygon(ln);
    } else if (kw == "l" || kw == "p") {
      ++lines_points;
    } else if (kw == "vt" || kw == "vn" || kw == "vp" || kw == "g" || kw == "o" || kw == "s" || kw == "usemtl" ||
               kw == "mtllib" || kw == "usemap" || kw == "maplib" || kw == "lod" || kw == "bevel" || kw == "c_interp" ||
               kw == "d_interp" || kw == "shadow_obj" || kw == "trace_obj") {
      // attributes and grouping: irrelevant to the geometry
    } else {
      if (unknown++ == 0) {
        unknown_kw = std::string(kw);
        unknown_line = ln;
      }
    }
  }
  // Positive indices may point forward in OBJ; check them against the final vertex count.
  for (std::size_t p = 0; p < s.num_polygons(); ++p)
    for (std::size_t j = s.off[p]; j < s.off[p + 1]; ++j)
      if (s.idx[j] >= static_cast<int>(s.V.size()))
        fail(path, "face " + std::to_string(p) + at_line(s.line[p]) + ": vertex index " + std::to_string(s.idx[j] + 1) +
                       " out of range (the file has " + std::to_string(s.V.size()) + " vertices)");
  if (lines_points) s.warnings.push_back(std::to_string(lines_points) + " line/point elements ('l', 'p') ignored");
  if (weighted) s.warnings.push_back(std::to_string(weighted) + " vertices with a weight w != 1 (ignored: x y z used as is)");
  if (unknown)
    s.warnings.push_back(std::to_string(unknown) + " lines with unknown OBJ keywords ignored (first: " + quote(unknown_kw) +
                         at_line(unknown_line) + ")");
  return s;
}

// ---------------------------------------------------------------------------------------------------------
// PLY and STL through OpenMesh.

// Records what a reader hands over, with no interpretation (unlike OpenMesh's ImporterT, which builds a
// half-edge mesh and rejects non-manifold faces).
class SoupImporter : public OpenMesh::IO::BaseImporter {
 public:
  std::vector<Vec3> V;
  std::vector<std::vector<int>> F;

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return push(Vec3(p[0], p[1], p[2])); }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override { return push(Vec3(p[0], p[1], p[2])); }
  OpenMesh::VertexHandle add_vertex() override { return push(Vec3::Zero()); }
  OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override { return OpenMesh::HalfedgeHandle(); }
  OpenMesh::FaceHandle add_face(const VHandles& h) override {
    std::vector<int> f(h.size());
    for (std::size_t i = 0; i < h.size(); ++i) f[i] = h[i].idx();
    F.push_back(std::move(f));
    return OpenMesh::FaceHandle(static_cast<int>(F.size()) - 1);
  }
  OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override { return OpenMesh::FaceHandle(); }
  void set_point(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& p) override {
    if (v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < V.size()) V[v.idx()] = Vec3(p[0], p[1], p[2]);
  }
  void reserve(unsigned, unsigned, unsigned) override {}  // header counts may lie: grow as data arrives
  std::size_t n_vertices() const override { return V.size(); }
  std::size_t n_faces() const override { return F.size(); }
  std::size_t n_edges() const override { return 0; }

  // Attributes we do not keep.
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(OpenMesh::FaceHandle, int) override {}
  void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}
  void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
  void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  OpenMesh::VertexHandle push(const Vec3& p) {
    V.push_back(p);
    return OpenMesh::VertexHandle(static_cast<int>(V.size()) - 1);
  }
};

// OpenMesh's reader singletons keep per-file state in members (the PLY header), so reads are serialised.
// Its console streams are muted for the duration: our error message says what went wrong, with numbers.
// (Muting rather than capturing: mostream::disconnect() never frees the target that connect() allocated,
// so a connect/disconnect per load leaks, and LeakSanitizer builds fail.)
std::mutex& openmesh_mutex() {
  static std::mutex m;
  return m;
}

class MuteOpenMeshStreams {
 public:
  MuteOpenMeshStreams() : err_(::omerr().is_enabled()), log_(::omlog().is_enabled()), out_(::omout().is_enabled()) {
    ::omerr().disable();
    ::omlog().disable();
    ::omout().disable();
  }
  ~MuteOpenMeshStreams() {
    // Drop what was buffered while muted, then restore the previous state.
    ::omerr().flush();
    ::omlog().flush();
    ::omout().flush();
    if (err_) ::omerr().enable();
    if (log_) ::omlog().enable();
    if (out_) ::omout().enable();
  }
  MuteOpenMeshStreams(const MuteOpenMeshStreams&) = delete;
  MuteOpenMeshStreams& operator=(const MuteOpenMeshStreams&) = delete;

 private:
  bool err_, log_, out_;
};

struct OpenMeshResult {
  bool ok = false;
  std::string said;  // an exception's message, if the reader threw
  SoupImporter soup;
};

OpenMeshResult read_with_openmesh(const std::string& path) {
  OpenMeshResult r;
  std::lock_guard<std::mutex> lock(openmesh_mutex());
  MuteOpenMeshStreams mute;
  OpenMesh::IO::Options opt;
  try {
    r.ok = OpenMesh::IO::IOManager().read(path, r.soup, opt);
  } catch (const std::exception& e) {
    r.ok = false;
    r.said = e.what();
  }
  return r;
}

Soup to_soup(SoupImporter&& imp) {
  Soup s;
  s.V = std::move(imp.V);
  for (const auto& f : imp.F) {
    s.idx.insert(s.idx.end(), f.begin(), f.end());
    s.end_polygon(0);
  }
  return s;
}

// Our own look at the PLY header: the announced counts, so that a short read is reported as truncation
// with numbers, and an early "not a PLY" for garbage.
Soup read_ply(const std::string& path, const std::string& buf) {
  if (buf.compare(0, 4, "ply\n") != 0 && buf.compare(0, 5, "ply\r\n") != 0)
    fail(path, "not a PLY file: it does not start with 'ply'");
  const std::size_t end = buf.find("end_header");
  if (end == std::string::npos || end > (1u << 20)) fail(path, "not a PLY file or truncated header: no 'end_header'");
  std::istringstream hdr(buf.substr(0, end));
  std::string line, format, element;
  long nv = -1, nf = -1;
  bool double_coords = false;
  while (std::getline(hdr, line)) {
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw == "format") ls >> format;
    if (kw == "property" && element == "vertex") {
      std::string type, prop;
      ls >> type >> prop;
      if ((type == "double" || type == "float64") && (prop == "x" || prop == "y" || prop == "z")) double_coords = true;
    }
    if (kw == "element") {
      long n = -1;
      ls >> element >> n;
      if (!ls || n < 0) fail(path, "malformed PLY header line " + quote(line));
      if (element == "vertex") nv = n;
      if (element == "face") nf = n;
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    fail(path, "malformed PLY header: unknown format " + quote(format));
  if (nv < 0) fail(path, "PLY header has no vertex element");
  if (nf < 0) fail(path, "file holds no faces (the PLY header has no face element)");
  auto r = read_with_openmesh(path);
  const std::size_t gv = r.soup.V.size(), gf = r.soup.F.size();
  const std::string said = r.said.empty() ? std::string() : " (OpenMesh: " + r.said + ")";
  if (!r.ok || gv < static_cast<std::size_t>(nv) || gf < static_cast<std::size_t>(nf))
    fail(path, "truncated or malformed " + format + " PLY: header announces " + std::to_string(nv) + " vertices and " +
                   std::to_string(nf) + " faces, the reader got " + std::to_string(gv) + " and " + std::to_string(gf) +
                   said);
  Soup s = to_soup(std::move(r.soup));
  if (double_coords) s.warnings.push_back("PLY stores double coordinates; OpenMesh's reader rounds them to float32");
  return s;
}

Soup read_stl(const std::string& path, const std::string& buf) {
  // The same binary/ASCII decision as OpenMesh: binary iff the size matches the announced triangle count.
  std::size_t expected = 0;
  bool binary = false;
  if (buf.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, buf.data() + 80, 4);
    binary = buf.size() == 84 + 50ull * n;
    expected = n;
  }
  if (binary && expected == 0) fail(path, "file holds no faces (binary STL announcing 0 triangles)");
  if (!binary) {
    // Binary files often start with "solid" too: only text that starts so is ASCII STL.
    const std::size_t start = buf.find_first_not_of(" \t\r\n");
    if (start == std::string::npos || lower(buf.substr(start, 5)) != "solid" ||
        first_binary_byte(buf) != std::string_view::npos) {
      if (buf.size() >= 84)
        fail(path, "truncated or corrupt binary STL: header announces " + std::to_string(expected) + " triangles (" +
                       std::to_string(84 + 50ull * expected) + " bytes), the file has " + std::to_string(buf.size()) +
                       " bytes");
      fail(path, "not an STL file: too short for binary STL and it does not start with 'solid'");
    }
    expected = 0;  // bytes 80..83 were text, not a count
    const std::string low = lower(buf);
    if (low.find("endsolid") == std::string::npos) fail(path, "truncated: ASCII STL without 'endsolid'");
    for (std::size_t p = low.find("endloop"); p != std::string::npos; p = low.find("endloop", p + 7)) ++expected;
  }
  auto r = read_with_openmesh(path);
  if (!r.ok) fail(path, "STL reader failed" + (r.said.empty() ? std::string() : " (OpenMesh: " + r.said + ")"));
  Soup s = to_soup(std::move(r.soup));
  // OpenMesh welds equal float positions and drops triangles whose corners weld together.
  if (expected > s.num_polygons()) s.reader_dropped = expected - s.num_polygons();
  return s;
}

// ---------------------------------------------------------------------------------------------------------
// Polygon → triangles.

// Splits polygon q (distinct indices, n ≥ 4) into n − 2 triangles with the polygon's orientation: a fan when
// strictly convex, ear clipping in the plane of the Newell normal otherwise (also when a corner is flat: a
// fan from a vertex collinear with two others would make a zero-area triangle and leave a hole). Returns
// false if no ear can be found (the outline folds over in projection); the caller then uses a fan and warns.
bool triangulate(const std::vector<Vec3>& V, const std::vector<int>& q, std::vector<Face>& out) {
  const std::size_t n = q.size();
  Vec3 N = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) N += V[q[i]].cross(V[q[(i + 1) % n]]);
  auto fan = [&] {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({q[0], q[i], q[i + 1]});
  };
  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i) {
    const Vec3& a = V[q[(i + n - 1) % n]];
    const Vec3& b = V[q[i]];
    const Vec3& c = V[q[(i + 1) % n]];
    if ((b - a).cross(c - b).dot(N) <= 0) convex = false;
  }
  if (convex || N.squaredNorm() == 0) {  // all collinear: the fan's zero-area triangles are dropped later
    fan();
    return true;
  }
  // Project onto the coordinate plane most orthogonal to N, keeping the outline counter-clockwise.
  int ax = 0;
  if (std::abs(N[1]) > std::abs(N[ax])) ax = 1;
  if (std::abs(N[2]) > std::abs(N[ax])) ax = 2;
  const int u = (ax + 1) % 3, w = (ax + 2) % 3;
  const double sgn = N[ax] > 0 ? 1.0 : -1.0;
  std::vector<std::array<double, 2>> P(n);
  for (std::size_t i = 0; i < n; ++i) P[i] = {V[q[i]][u], sgn * V[q[i]][w]};
  auto cross2 = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (P[b][0] - P[a][0]) * (P[c][1] - P[a][1]) - (P[b][1] - P[a][1]) * (P[c][0] - P[a][0]);
  };
  std::vector<std::size_t> ring(n);
  std::iota(ring.begin(), ring.end(), 0);
  std::vector<Face> tris;
  while (ring.size() > 3) {
    bool clipped = false;
    const std::size_t m = ring.size();
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const std::size_t a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
      if (cross2(a, b, c) <= 0) continue;  // reflex or flat corner
      bool inside = false;
      for (std::size_t j = 0; j < m && !inside; ++j) {
        const std::size_t p = ring[j];
        if (p == a || p == b || p == c) continue;
        inside = cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
      }
      if (inside) continue;
      tris.push_back({q[a], q[b], q[c]});
      ring.erase(ring.begin() + static_cast<long>(i));
      clipped = true;
    }
    if (!clipped) {
      fan();
      return false;
    }
  }
  tris.push_back({q[ring[0]], q[ring[1]], q[ring[2]]});
  out.insert(out.end(), tris.begin(), tris.end());
  return true;
}

// ---------------------------------------------------------------------------------------------------------
// Soup → checked triangle mesh + report.

LoadedMesh build(const std::string& path, const std::string& format, Soup&& s, const LoadOptions& opt) {
  LoadedMesh out;
  LoadReport& r = out.report;
  r.path = path;
  r.format = format;
  r.file_vertices = s.V.size();
  r.file_faces = s.num_polygons() + s.reader_dropped;
  r.warnings = std::move(s.warnings);
  if (s.V.empty()) fail(path, "file holds no vertices");
  if (r.file_faces == 0) fail(path, "file holds no faces");
  const int nv = static_cast<int>(s.V.size());
  for (std::size_t i = 0; i < s.V.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(s.V[i][k]))
        fail(path, "vertex " + std::to_string(i) + " has a non-finite coordinate (" + nonfinite_name(s.V[i][k]) + ")");

  // Polygons → triangles, with every index checked.
  std::vector<Face> tris;
  tris.reserve(s.idx.size());
  std::size_t collapsed = 0, fan_fallback = 0;
  std::vector<int> q;
  for (std::size_t p = 0; p < s.num_polygons(); ++p) {
    const std::size_t b = s.off[p], n = s.off[p + 1] - b;
    auto where = [&] { return "face " + std::to_string(p) + at_line(s.line[p]); };  // only built for messages
    if (n < 3) fail(path, where() + " has " + std::to_string(n) + " vertices; a face needs at least 3");
    for (std::size_t j = b; j < b + n; ++j)
      if (s.idx[j] < 0 || s.idx[j] >= nv)
        fail(path, where() + ": vertex index " + std::to_string(s.idx[j]) + " out of range (the file has " +
                       std::to_string(nv) + " vertices)");
    if (n == 3) {  // repeated indices here are a degenerate triangle, counted below
      tris.push_back({s.idx[b], s.idx[b + 1], s.idx[b + 2]});
      continue;
    }
    // A polygon: consecutive repeats ("0 1 1 2") are a common encoding of a smaller polygon; collapse them.
    q.clear();
    for (std::size_t j = b; j < b + n; ++j)
      if (q.empty() || q.back() != s.idx[j]) q.push_back(s.idx[j]);
    while (q.size() > 1 && q.front() == q.back()) q.pop_back();
    std::vector<int> sorted = q;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t distinct = static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (distinct < 3)
      fail(path, where() + ": polygon with " + std::to_string(n) + " vertex indices has " + std::to_string(distinct) +
                     " distinct vertices and cannot be triangulated");
    if (distinct != q.size())
      fail(path, where() + ": polygon repeats a vertex index non-consecutively (it touches itself) and cannot be "
                         "triangulated");
    if (q.size() < n) ++collapsed;
    if (q.size() == 3) {
      tris.push_back({q[0], q[1], q[2]});
      continue;
    }
    ++r.polygons_triangulated;
    if (!triangulate(s.V, q, tris)) ++fan_fallback;
  }
  if (collapsed) r.warnings.push_back(std::to_string(collapsed) + " polygons had consecutive repeated vertex indices (collapsed)");
  if (r.polygons_triangulated)
    r.warnings.push_back(std::to_string(r.polygons_triangulated) + " polygons with more than 3 vertices triangulated");
  if (fan_fallback)
    r.warnings.push_back(std::to_string(fan_fallback) +
                         " polygons could not be ear-clipped (outline folds over in projection: non-planar or "
                         "self-intersecting); fan used");

  // Exact duplicate positions among referenced vertices (sorted, so the count is order-independent).
  std::vector<char> referenced(nv, 0);
  for (const auto& t : tris)
    for (int v : t) referenced[v] = 1;
  {
    std::vector<int> order;
    for (int v = 0; v < nv; ++v)
      if (referenced[v]) order.push_back(v);
    auto less = [&](int a, int b) {
      const Vec3 &pa = s.V[a], &pb = s.V[b];
      if (pa[0] != pb[0]) return pa[0] < pb[0];
      if (pa[1] != pb[1]) return pa[1] < pb[1];
      if (pa[2] != pb[2]) return pa[2] < pb[2];
      return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    std::vector<int> rep(nv);
    std::iota(rep.begin(), rep.end(), 0);
    for (std::size_t i = 1; i < order.size(); ++i)
      if (s.V[order[i]] == s.V[order[i - 1]]) {
        ++r.duplicate_vertices;
        rep[order[i]] = rep[order[i - 1]];  // the lowest index of the run: sorted by index within equal positions
      }
    if (r.duplicate_vertices) {
      if (opt.merge_duplicate_vertices) {
        for (auto& t : tris)
          for (int& v : t) v = rep[v];
        r.duplicates_merged = r.duplicate_vertices;
        r.warnings.push_back(std::to_string(r.duplicate_vertices) + " duplicate vertices (exactly equal positions) merged");
      } else {
        r.warnings.push_back(std::to_string(r.duplicate_vertices) + " duplicate vertices (exactly equal positions) kept");
      }
    }
  }

  // Degenerate triangles: a repeated index, or exactly zero area.
  Mesh& m = out.mesh;
  m.V = std::move(s.V);
  m.F.reserve(tris.size());
  r.degenerate_faces = s.reader_dropped;
  for (const auto& t : tris) {
    const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (repeated || (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]) == Vec3::Zero()) {
      ++r.degenerate_faces;
      continue;
    }
    m.F.push_back(t);
  }
  if (r.degenerate_faces)
    r.warnings.push_back(std::to_string(r.degenerate_faces) + " degenerate faces (repeated vertex or zero area) dropped");
  {
    // Faces over the same three vertices as an earlier face, whatever their order or orientation: kept
    // (they are what the file says) but they make the edges non-manifold or misoriented, so say why.
    std::vector<std::array<int, 3>> keys(m.nf());
    for (std::size_t f = 0; f < m.nf(); ++f) {
      keys[f] = m.F[f];
      std::sort(keys[f].begin(), keys[f].end());
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i) r.duplicate_faces += keys[i] == keys[i - 1];
    if (r.duplicate_faces)
      r.warnings.push_back(std::to_string(r.duplicate_faces) + " duplicate faces (same three vertices as another face) kept");
  }
  if (m.F.empty()) fail(path, "all " + std::to_string(r.file_faces) + " faces are degenerate: no usable face");

  if (opt.drop_unreferenced) {
    r.unreferenced_removed = remove_unreferenced_vertices(m);
    if (r.unreferenced_removed)
      r.warnings.push_back(std::to_string(r.unreferenced_removed) + " unreferenced vertices removed");
  } else {
    std::vector<char> used(m.nv(), 0);
    for (const auto& t : m.F)
      for (int v : t) used[v] = 1;
    const auto unused = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
    if (unused) r.warnings.push_back(std::to_string(unused) + " unreferenced vertices kept");
  }

  // Topology: edges, fans, loops, components.
  const Topology t = Topology::build(m);
  const TopologySummary sum = summarize_topology(m, t);
  r.nonmanifold_edges = t.nonmanifold_edges;
  {
    std::vector<int> count(t.num_edges(), 0), forward(t.num_edges(), 0);
    for (std::size_t f = 0; f < m.nf(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int e = t.face_edges[f][k];
        ++count[e];
        if (m.F[f][(k + 1) % 3] == t.edges[e][0]) ++forward[e];
      }
    for (std::size_t e = 0; e < t.num_edges(); ++e) {
      if (count[e] == 1) ++r.boundary_edges;
      if (count[e] == 2 && forward[e] != 1) ++r.misoriented_edges;
    }
  }
  // A vertex is manifold when its incident faces form one fan: faces are linked when they share an edge at
  // the vertex, i.e. another common vertex; more than one linked group means surfaces pinched together.
  {
    std::vector<std::pair<int, int>> nb;  // (other vertex, local face index)
    std::vector<int> parent;
    for (int v = 0; v < static_cast<int>(m.nv()); ++v) {
      const int b = t.vf_offset[v], d = t.vf_offset[v + 1] - b;
      if (d <= 1) continue;
      nb.clear();
      parent.resize(d);
      std::iota(parent.begin(), parent.end(), 0);
      for (int i = 0; i < d; ++i)
        for (int w : m.F[t.vf[b + i]])
          if (w != v) nb.emplace_back(w, i);
      std::sort(nb.begin(), nb.end());
      auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      int groups = d;
      for (std::size_t i = 1; i < nb.size(); ++i)
        if (nb[i].first == nb[i - 1].first) {
          const int x = find(nb[i].second), y = find(nb[i - 1].second);
          if (x != y) {
            parent[x] = y;
            --groups;
          }
        }
      if (groups > 1) ++r.nonmanifold_vertices;
    }
  }
  r.boundary_loops = sum.boundary_loops;
  r.components = sum.components;
  r.euler = sum.euler_characteristic;
  r.genus = sum.genus;
  r.closed = r.boundary_edges == 0 && r.nonmanifold_edges == 0;
  if (r.nonmanifold_edges) r.warnings.push_back(std::to_string(r.nonmanifold_edges) + " non-manifold edges (more than two faces)");
  if (r.nonmanifold_vertices)
    r.warnings.push_back(std::to_string(r.nonmanifold_vertices) + " non-manifold vertices (faces around them form several fans)");
  if (r.misoriented_edges)
    r.warnings.push_back(std::to_string(r.misoriented_edges) + " edges where the two faces disagree on orientation");
  if (r.boundary_loops)
    r.warnings.push_back("open surface: " + std::to_string(r.boundary_loops) + " boundary loops (" +
                         std::to_string(r.boundary_edges) + " boundary edges)");
  if (r.components > 1) r.warnings.push_back(std::to_string(r.components) + " connected components");

  // Orientation: only a closed, consistently oriented surface has a meaningful volume sign.
  r.signed_volume = signed_volume(m);
  r.inward = r.closed && r.misoriented_edges == 0 && r.signed_volume < 0;
  if (r.inward) {
    char msg[128];
    if (opt.fix_orientation) {
      flip_orientation(m);
      r.flipped = true;
      std::snprintf(msg, sizeof msg, "faces point inward (signed volume %.3g); all faces flipped", r.signed_volume);
    } else {
      std::snprintf(msg, sizeof msg, "faces point inward (signed volume %.3g); not flipped", r.signed_volume);
    }
    r.warnings.push_back(msg);
  }
  r.vertices = m.nv();
  r.faces = m.nf();
  r.bbox_diagonal = bbox_diagonal(m);
  r.mean_edge = mean_edge_length(m);
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Writers.

void append_double(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest form that parses back to exactly x
  s.append(buf, r.ptr);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("save_mesh: cannot write " + path + ": " + std::strerror(errno));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw std::runtime_error("save_mesh: write failed: " + path);
}

std::string off_text(const Mesh& m) {
  std::string s = "OFF\n" + std::to_string(m.nv()) + " " + std::to_string(m.nf()) + " 0\n";
  s.reserve(s.size() + 60 * m.nv() + 24 * m.nf());
  for (const auto& p : m.V) {
    for (int k = 0; k < 3; ++k) {
      if (k) s += ' ';
      append_double(s, p[k]);
    }
    s += '\n';
  }
  for (const auto& f : m.F) s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}

std::string obj_text(const Mesh& m) {
  std::string s = "# umbibatch\n";
  s.reserve(s.size() + 60 * m.nv() + 24 * m.nf());
  for (const auto& p : m.V) {
    s += "v";
    for (int k = 0; k < 3; ++k) {
      s += ' ';
      append_double(s, p[k]);
    }
    s += '\n';
  }
  for (const auto& f : m.F)
    s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  return s;
}

void write_stl(const std::string& path, const Mesh& m) {
  std::string b(80, '\0');
  std::memcpy(b.data(), "umbibatch binary STL", 20);
  auto put = [&b](auto v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(static_cast<std::uint32_t>(m.nf()));
  for (std::size_t f = 0; f < m.nf(); ++f) {
    Vec3 n = face_normal_area(m, f);
    if (n.norm() > 0) n.normalize();
    for (int k = 0; k < 3; ++k) put(static_cast<float>(n[k]));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put(static_cast<float>(m.V[m.F[f][c]][k]));
    put(static_cast<std::uint16_t>(0));
  }
  write_text(path, b);
}

}  // namespace

LoadedMesh load_mesh(const std::string& path, const LoadOptions& options) {
  const std::string ext = extension_of(path);
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    fail(path, "unknown mesh file extension " + quote(ext.empty() ? std::string("(none)") : "." + ext) +
                   " (supported: .off .obj .ply .stl)");
  check_exists(path);
  const std::string buf = read_all(path);
  if (buf.empty()) fail(path, "file is empty");
  Soup s;
  if (ext == "off") s = read_off(path, buf);
  else if (ext == "obj") s = read_obj(path, buf);
  else if (ext == "ply") s = read_ply(path, buf);
  else s = read_stl(path, buf);
  return build(path, ext, std::move(s), options);
}

std::string format_report(const LoadReport& r) {
  std::ostringstream o;
  char g[64];
  auto num = [&g](double x) {
    std::snprintf(g, sizeof g, "%.6g", x);
    return std::string(g);
  };
  o << r.path << " (" << r.format << ")\n";
  o << "  file:      " << r.file_vertices << " vertices, " << r.file_faces << " faces\n";
  o << "  mesh:      " << r.vertices << " vertices, " << r.faces << " triangles";
  if (r.polygons_triangulated) o << " (" << r.polygons_triangulated << " polygons triangulated)";
  o << "\n";
  o << "  topology:  " << (r.closed ? "closed" : "open") << ", " << r.components << " component" << (r.components == 1 ? "" : "s")
    << ", " << r.boundary_loops << " boundary loop" << (r.boundary_loops == 1 ? "" : "s") << ", chi = " << r.euler
    << ", genus " << r.genus << "\n";
  o << "  geometry:  bbox diagonal " << num(r.bbox_diagonal) << ", mean edge " << num(r.mean_edge) << ", signed volume "
    << num(r.signed_volume) << (r.inward ? (r.flipped ? " (inward, flipped)" : " (inward, not flipped)") : "") << "\n";
  o << "  defects:   " << r.unreferenced_removed << " unreferenced removed, " << r.duplicate_vertices << " duplicate vertices";
  if (r.duplicates_merged) o << " (" << r.duplicates_merged << " merged)";
  o << ", " << r.degenerate_faces << " degenerate faces, " << r.nonmanifold_edges << " non-manifold edges, "
    << r.nonmanifold_vertices << " non-manifold vertices, " << r.misoriented_edges << " misoriented edges, "
    << r.duplicate_faces << " duplicate faces\n";
  if (r.warnings.empty()) {
    o << "  warnings:  none\n";
  } else {
    o << "  warnings:\n";
    for (const auto& w : r.warnings) o << "    - " << w << "\n";
  }
  return o.str();
}

void save_mesh(const std::string& path, const Mesh& m) {
  const std::string ext = extension_of(path);
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    throw std::invalid_argument("save_mesh: " + path + ": unknown extension (supported: .off .obj .ply .stl)");
  for (std::size_t i = 0; i < m.nv(); ++i)
    if (!m.V[i].allFinite())
      throw std::invalid_argument("save_mesh: " + path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (std::size_t f = 0; f < m.nf(); ++f)
    for (int v : m.F[f])
      if (v < 0 || static_cast<std::size_t>(v) >= m.nv())
        throw std::invalid_argument("save_mesh: " + path + ": face " + std::to_string(f) + " has vertex index " +
                                    std::to_string(v) + " out of range");
  if (ext == "off") write_text(path, off_text(m));
  else if (ext == "obj") write_text(path, obj_text(m));
  else if (ext == "ply") write_ply(path, m);
  else write_stl(path, m);
}

}  // namespace umbi
