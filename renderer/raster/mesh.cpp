#include "mesh.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <set>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <fstream>
#include <sstream>

#include "../io/files.h"
#include "math/scalar.h"

namespace kaiten {

void Mesh::validate() const {
  const std::size_t n = positions.size();
  if (normals.size() != n)
    throw MeshError("mesh has " + std::to_string(n) + " positions but " + std::to_string(normals.size()) + " normals");
  if (!uvs.empty() && uvs.size() != n) throw MeshError("mesh has " + std::to_string(uvs.size()) + " UVs for " + std::to_string(n) + " vertices");
  if (!colors.empty() && colors.size() != n)
    throw MeshError("mesh has " + std::to_string(colors.size()) + " colours for " + std::to_string(n) + " vertices");
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (std::uint32_t i : triangles[t])
      if (i >= n)
        throw MeshError("triangle " + std::to_string(t) + " uses vertex " + std::to_string(i) + " of " + std::to_string(n));
}

void compute_normals(Mesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), Vec3f{});
  for (const auto& t : mesh.triangles) {
    const Vec3f p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    const Vec3f n = cross(p[1] - p[0], p[2] - p[0]);
    const float len = length(n);
    if (!(len > 0)) continue;  // a degenerate triangle has no direction to give
    for (int k = 0; k < 3; ++k) {  // weighted by the triangle's angle at the corner, as Blender shades smooth
      const Vec3f u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const float lu = length(u), lv = length(v);
      const float angle = lu > 0 && lv > 0 ? std::acos(std::clamp(dot(u, v) / (lu * lv), -1.0f, 1.0f)) : 0.0f;
      mesh.normals[t[std::size_t(k)]] += n * (angle / len);
    }
  }
  for (auto& n : mesh.normals) {
    const float len = length(n);
    n = len > 0 ? n / len : Vec3f{0, 0, 1};
  }
}

double normals_against_winding(const Mesh& mesh) {
  if (mesh.normals.size() != mesh.positions.size() || mesh.triangles.empty()) return 0;
  std::size_t against = 0, counted = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3f a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const Vec3f face = cross(b - a, c - a);
    if (!(dot(face, face) > 0)) continue;  // a degenerate triangle says nothing
    const Vec3f stored = mesh.normals[t[0]] + mesh.normals[t[1]] + mesh.normals[t[2]];
    ++counted;
    if (dot(face, stored) < 0) ++against;
  }
  return counted ? double(against) / double(counted) : 0;
}

namespace {

// Appends a grid of (cols + 1) x (rows + 1) vertices from f(u, v) -> (position, normal)
// and its quads as two counter-clockwise triangles each.
template <class F> void add_surface(Mesh& m, int cols, int rows, F&& f) {
  const auto base = std::uint32_t(m.positions.size());
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c) {
      const float u = float(c) / float(cols), v = float(r) / float(rows);
      const auto [p, n] = f(u, v);
      m.positions.push_back(p);
      m.normals.push_back(n);
      m.uvs.push_back({u, v});
    }
  const auto at = [&](int c, int r) { return base + std::uint32_t(r * (cols + 1) + c); };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      m.triangles.push_back({at(c, r), at(c + 1, r), at(c + 1, r + 1)});
      m.triangles.push_back({at(c, r), at(c + 1, r + 1), at(c, r + 1)});
    }
}

// A disc at height y facing up (+1) or down (-1).
void add_disc(Mesh& m, float radius, float y, float facing, int segments) {
  const auto centre = std::uint32_t(m.positions.size());
  m.positions.push_back({0, y, 0});
  m.normals.push_back({0, facing, 0});
  m.uvs.push_back({0.5f, 0.5f});
  for (int i = 0; i <= segments; ++i) {
    const float a = 2 * pi<float> * float(i) / float(segments);
    m.positions.push_back({radius * std::cos(a), y, -radius * std::sin(a)});
    m.normals.push_back({0, facing, 0});
    m.uvs.push_back({0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::sin(a)});
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t a = centre + 1 + std::uint32_t(i), b = a + 1;
    if (facing > 0) m.triangles.push_back({centre, a, b}); else m.triangles.push_back({centre, b, a});
  }
}

// tinyobjloader reads leniently: "nan", "1.2.3" or "f x y z" become zeros, and what it
// does reject it words in its own terms. kaiten reads strictly, so a first pass checks every
// statement it uses and names the line of a problem: vertex data must be finite numbers; a
// face corner is i, i/j, i//k or i/j/k (a line's i or i/j, a point's i) with whole-number
// indices that exist (negative ones count back from the vertices read so far); normals on
// every face corner or on none. The pass reads the text in place, in one go: it stops at the
// first problem, except that an index past the file's last vertex is known only at its end.

// The next word of `line` from `at` on (empty at its end), as tinyobjloader splits words: at
// spaces and tabs only (a form feed is part of a word).
std::string_view next_word(std::string_view line, std::size_t& at) {
  while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
  const std::size_t start = at;
  while (at < line.size() && line[at] != ' ' && line[at] != '\t') ++at;
  return line.substr(start, at - start);
}

// A word for a message, quoted, with control and non-ASCII bytes as \xNN.
std::string shown(std::string_view word) {
  std::string out = "'";
  for (unsigned char c : word) {
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out + "'";
}

// Whether a word could be an OBJ statement's keyword (cstype, curv2, ...): a short lowercase
// word. Any other is not repeated in a message: a file that is no OBJ at all (a scene naming
// the wrong file, in CI running untrusted scenes: a file of secrets) is not echoed.
bool obj_keyword(std::string_view w) {
  if (w.empty() || w.size() > 16 || !(std::islower(static_cast<unsigned char>(w[0])) || w[0] == '_')) return false;
  return std::all_of(w.begin(), w.end(), [](char c) { return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_'; });
}

// A decimal number as OBJ writes one: [+-]digits[.digits][(e|E)[+-]digits], or .digits.
bool decimal_number(std::string_view w) {
  std::size_t i = 0, digits = 0;
  if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
  while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i, ++digits;
  if (i < w.size() && w[i] == '.') {
    ++i;
    while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
    ++i;
    if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
    std::size_t exponent = 0;
    while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i, ++exponent;
    if (exponent == 0) return false;
  }
  return i == w.size();
}

// A whole number: [-]digits.
bool whole_number(std::string_view w) {
  const std::size_t start = !w.empty() && w[0] == '-' ? 1 : 0;
  return w.size() > start && w.find_first_not_of("0123456789", start) == std::string_view::npos;
}

// The word as strtod and strtol read it: NUL-terminated (words are short; a long one is copied).
class CWord {
 public:
  explicit CWord(std::string_view w) {
    if (w.size() < sizeof small_) {
      w.copy(small_, w.size()), small_[w.size()] = '\0';
    } else {
      large_.assign(w);
    }
  }
  const char* c_str() const { return large_.empty() ? small_ : large_.c_str(); }

 private:
  char small_[48];
  std::string large_;
};

// Calls `line(n, text)` for each line of `raw`, numbered from 1: lines end at \n, \r\n or a
// lone \r, as tinyobjloader reads them (found by fuzz_obj).
template <class F> void for_each_line(std::string_view raw, F&& line) {
  std::size_t n = 1, start = 0;
  while (start < raw.size()) {
    std::size_t end = start;
    while (end < raw.size() && raw[end] != '\n' && raw[end] != '\r') ++end;
    line(n++, raw.substr(start, end - start));
    start = end + (end + 1 < raw.size() && raw[end] == '\r' && raw[end + 1] == '\n' ? 2 : 1);
  }
}

void check_obj_text(const std::string& name, std::string_view raw, std::size_t max_triangles) {
  std::size_t counts[3] = {0, 0, 0};  // v, vt, vn
  static constexpr const char* kWhat[3] = {"vertex", "texture coordinate", "normal"};
  // Positive indices may name vertices defined further on, so those past the count so far
  // are checked at the end. The first face past the file's last vertex is one that raised the
  // largest index yet: those are kept, in order.
  struct Raised {
    std::size_t line;
    std::string index;  // "face index 7", as the message names it
    long value;
  };
  std::vector<Raised> raised[3];
  std::size_t triangles = 0;  // after triangulation: a face of k corners makes k - 2
  std::optional<bool> normals;  // whether the first face's corners have normals
  std::size_t normals_line = 0;
  const auto fail = [&](std::size_t n, const std::string& why) {
    throw MeshError(name + ":" + std::to_string(n) + ": " + why);
  };
  for_each_line(raw, [&](std::size_t n, std::string_view line) {
    if (line.find('\0') != std::string_view::npos) fail(n, "the line holds a NUL byte: not a text OBJ file");
    std::size_t at = 0;
    const std::string_view key = next_word(line, at);
    if (key.empty() || key[0] == '#') return;
    const std::size_t rest = at;  // where the statement's values begin
    std::size_t values = 0;
    for (std::size_t i = rest; !next_word(line, i).empty();) ++values;
    if (key == "v" || key == "vt" || key == "vn") {
      for (std::string_view w = next_word(line, at); !w.empty(); w = next_word(line, at)) {
        const CWord word(w);
        char* end = nullptr;
        const double x = std::strtod(word.c_str(), &end);
        if (*end == '\0' && !std::isfinite(x)) fail(n, shown(w) + " is not a finite number");  // nan, inf
        if (!decimal_number(w)) fail(n, shown(w) + " is not a number");
        if (std::abs(x) > 3.4e38) fail(n, shown(w) + " is not a finite number a float can hold");
      }
      const std::size_t need = key == "vt" ? 1 : 3;
      if (values < need) fail(n, "'" + std::string(key) + "' needs at least " + std::to_string(need) + " numbers");
      ++counts[key == "v" ? 0 : (key == "vt" ? 1 : 2)];
      return;
    }
    if (key != "f" && key != "l" && key != "p") {
      if (key != "o" && key != "g" && key != "s" && key != "usemtl" && key != "mtllib")
        fail(n, obj_keyword(key) ? "unsupported statement " + shown(key)
                                 : "the line begins with no OBJ statement (v, vt, vn, f, l, p, o, g, s, usemtl, mtllib): is this an OBJ file?");
      return;
    }
    if (key == "f" && values > 2 && (triangles += values - 2) > max_triangles)
      fail(n, "the mesh has more than " + std::to_string(max_triangles) + " triangles by this line, more than kaiten may draw here");
    const char kind = key[0];  // 'f', 'l' or 'p'
    // Faces take i, i/j, i//k, i/j/k; lines i or i/j; points i (kaiten draws only faces,
    // but tinyobjloader reads all three and rejects bad indices in any of them).
    const std::size_t max_parts = kind == 'f' ? 3 : (kind == 'l' ? 2 : 1);
    const char* forms = kind == 'f' ? "i, i/j, i//k or i/j/k" : (kind == 'l' ? "i or i/j" : "i");
    const char* what_corner = kind == 'f' ? "a face corner" : (kind == 'l' ? "a line vertex" : "a point");
    for (std::string_view w = next_word(line, at); !w.empty(); w = next_word(line, at)) {
      std::string_view parts[3];
      std::size_t part_count = 0;
      for (std::size_t start = 0;;) {
        const std::size_t slash = w.find('/', start);
        if (part_count < 3) parts[part_count] = w.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
        ++part_count;
        if (slash == std::string_view::npos) break;
        start = slash + 1;
      }
      // i, i/j, i//k, i/j/k: the position always, a normal after a second slash.
      const bool form_ok = part_count <= max_parts && !parts[0].empty() && !(part_count == 2 && parts[1].empty()) &&
                           !(part_count == 3 && parts[2].empty());
      if (!form_ok) fail(n, shown(w) + " is not " + what_corner + " (" + forms + ")");
      for (std::size_t k = 0; k < part_count; ++k) {
        if (parts[k].empty()) continue;  // i//k: no texture coordinate
        errno = 0;
        const bool whole = whole_number(parts[k]);
        const long i = whole ? std::strtol(CWord(parts[k]).c_str(), nullptr, 10) : 0;
        if (!whole || errno == ERANGE) fail(n, shown(w) + " is not " + what_corner + " (" + forms + ")");
        const std::string index = std::string(kind == 'f' ? "face index " : "index ") + std::string(parts[k]);
        if (i == 0) fail(n, index + " refers to a " + kWhat[k] + " that does not exist (OBJ counts them from 1)");
        if (i < 0 && std::size_t(-(i + 1)) >= counts[k])
          fail(n, index + " refers to a " + kWhat[k] + " that does not exist (there are " + std::to_string(counts[k]) + " before this line)");
        if (i > 0 && std::size_t(i) > counts[k] && (raised[k].empty() || i > raised[k].back().value))
          raised[k].push_back({n, index, i});
      }
      if (kind != 'f') continue;
      const bool has_normal = part_count == 3;
      if (!normals) normals = has_normal, normals_line = n;
      if (*normals != has_normal)
        fail(n, "corner " + shown(w) + " " + (has_normal ? "has a normal" : "has no normal") + " but the face on line " +
                    std::to_string(normals_line) + (has_normal ? " has none" : " has one") + ": give every corner a normal, or none");
    }
    if (kind == 'f' && values < 3) fail(n, "a face needs at least 3 corners");
    // tinyobjloader triangulates a polygon in time that grows with the square of its corners
    // (200,000 took a minute), and no modeller writes such a face: assimp's limit.
    if (kind == 'f' && values > 32767) fail(n, "a face of " + std::to_string(values) + " corners: kaiten reads faces of up to 32,767");
    if (kind == 'l' && values < 2) fail(n, "a line needs at least 2 vertices");
    if (kind == 'p' && values < 1) fail(n, "'p' needs at least 1 vertex");
  });
  // The first line whose index is past the last of its kind (the vertex's on a tie).
  const Raised* first = nullptr;
  std::size_t first_kind = 0;
  for (std::size_t k = 0; k < 3; ++k)
    for (const Raised& r : raised[k])
      if (std::size_t(r.value) > counts[k]) {
        if (!first || r.line < first->line) first = &r, first_kind = k;
        break;
      }
  if (first)
    fail(first->line, first->index + " refers to a " + kWhat[first_kind] + " that does not exist (there are " + std::to_string(counts[first_kind]) + ")");
}

void require(bool ok, const std::string& what) {
  if (!ok) throw MeshError(what);
}

}  // namespace

Mesh make_cube(float h) {
  Mesh m;
  struct Face { Vec3f n, u, v, color; };
  // Each face: normal, and two in-plane axes with u x v = n (counter-clockwise from outside).
  const Face faces[] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}, {0.85f, 0.12f, 0.10f}},   // +X red
      {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0.10f, 0.75f, 0.80f}},   // -X cyan
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {0.15f, 0.70f, 0.20f}},   // +Y green
      {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {0.75f, 0.20f, 0.75f}},   // -Y magenta
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0.15f, 0.30f, 0.90f}},    // +Z blue
      {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {0.90f, 0.80f, 0.15f}},  // -Z yellow
  };
  for (const Face& f : faces) {
    const auto base = std::uint32_t(m.positions.size());
    const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : corners) {
      m.positions.push_back((f.n + f.u * c[0] + f.v * c[1]) * h);
      m.normals.push_back(f.n);
      m.uvs.push_back({0.5f * (c[0] + 1), 0.5f * (c[1] + 1)});
      m.colors.push_back(f.color);
    }
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

Mesh make_uv_sphere(float radius, int segments, int rings) {
  require(radius > 0 && segments >= 3 && rings >= 2, "sphere needs radius > 0, segments >= 3, rings >= 2");
  Mesh m;
  add_surface(m, segments, rings, [&](float u, float v) {
    const float theta = 2 * pi<float> * u, phi = pi<float> * (1 - v);  // v = 0 at the south pole
    const Vec3f n{std::sin(phi) * std::cos(theta), std::cos(phi), -std::sin(phi) * std::sin(theta)};
    return std::pair{n * radius, n};
  });
  return m;
}

Mesh make_torus(float R, float r, int major_segments, int minor_segments) {
  require(R > 0 && r > 0 && major_segments >= 3 && minor_segments >= 3,
          "torus needs radii > 0 and at least 3 segments each way");
  Mesh m;
  add_surface(m, major_segments, minor_segments, [&](float u, float v) {
    const float a = 2 * pi<float> * u, b = 2 * pi<float> * v;
    const Vec3f ring{std::cos(a), 0, -std::sin(a)};  // counter-clockwise about +Y
    const Vec3f n = ring * std::cos(b) + Vec3f{0, std::sin(b), 0};
    return std::pair{ring * R + n * r, n};
  });
  return m;
}

Mesh make_cylinder(float radius, float height, int segments) {
  require(radius > 0 && height > 0 && segments >= 3, "cylinder needs radius > 0, height > 0, segments >= 3");
  Mesh m;
  add_surface(m, segments, 1, [&](float u, float v) {
    const float a = 2 * pi<float> * u;
    const Vec3f n{std::cos(a), 0, -std::sin(a)};
    return std::pair{n * radius + Vec3f{0, (v - 0.5f) * height, 0}, n};
  });
  add_disc(m, radius, height / 2, 1, segments);
  add_disc(m, radius, -height / 2, -1, segments);
  return m;
}

Mesh make_cone(float radius, float height, int segments) {
  require(radius > 0 && height > 0 && segments >= 3, "cone needs radius > 0, height > 0, segments >= 3");
  Mesh m;
  const float slope = radius / height;  // the side normal tilts up by atan(r / h)
  add_surface(m, segments, 1, [&](float u, float v) {
    const float a = 2 * pi<float> * u;
    const Vec3f dir{std::cos(a), 0, -std::sin(a)};
    const Vec3f n = normalize(dir + Vec3f{0, slope, 0});
    return std::pair{dir * (radius * (1 - v)) + Vec3f{0, v * height, 0}, n};
  });
  add_disc(m, radius, 0, -1, segments);
  return m;
}

Mesh make_arrow(float length, float shaft_radius, float head_radius, float head_length, int segments) {
  require(length > head_length && head_length > 0 && shaft_radius > 0 && head_radius > shaft_radius,
          "arrow needs length > head length > 0 and head radius > shaft radius > 0");
  Mesh shaft = make_cylinder(shaft_radius, length - head_length, segments);
  for (auto& p : shaft.positions) p.y += (length - head_length) / 2;
  Mesh head = make_cone(head_radius, head_length, segments);
  const auto base = std::uint32_t(shaft.positions.size());
  for (std::size_t i = 0; i < head.positions.size(); ++i) {
    shaft.positions.push_back(head.positions[i] + Vec3f{0, length - head_length, 0});
    shaft.normals.push_back(head.normals[i]);
    shaft.uvs.push_back(head.uvs[i]);
  }
  for (const auto& t : head.triangles) shaft.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return shaft;
}

Mesh make_grid(float size, int cells) {
  require(size > 0 && cells >= 1, "grid needs size > 0 and at least one cell");
  Mesh m;
  add_surface(m, cells, cells, [&](float u, float v) {
    return std::pair{Vec3f{(u - 0.5f) * size, 0, (0.5f - v) * size}, Vec3f{0, 1, 0}};
  });
  return m;
}

Mesh load_obj(const std::filesystem::path& path, std::size_t max_triangles, ObjNotes* notes) {
  FileBytes file;
  try {
    file = read_file(path, "mesh", kMaxObjBytes);
  } catch (const FileError& e) {
    throw MeshError(e.what());
  }
  const std::string_view text(reinterpret_cast<const char*>(file.bytes.data()), file.bytes.size());
  if (notes) notes->read.push_back(path);
  // The material libraries its mtllib lines name, beside it, read through the one reader.
  std::string materials;
  std::set<std::string> named;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.rfind("mtllib", 0) != 0 || line.size() < 7 || (line[6] != ' ' && line[6] != '\t')) continue;
    std::string rest(line.substr(7));
    while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ' || rest.back() == '\t')) rest.pop_back();
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.erase(0, 1);
    if (rest.empty() || !named.insert(rest).second) continue;
    const std::filesystem::path library = path.parent_path() / rest;
    try {
      const FileBytes m = read_file(library, "material library", kMaxObjBytes);
      materials.append(m.bytes.begin(), m.bytes.end());
      materials += "\n";
      if (notes) notes->read.push_back(library);
    } catch (const FileError& e) {
      if (notes) notes->read.push_back(library);  // watched: it may yet be written
      if (notes) notes->warnings.push_back(path.string() + ": its material library " + rest + " cannot be read (" + e.what() + "): drawn without its colours");
    }
  }
  return parse_obj(text, path.string(), max_triangles, materials);
}

namespace {
// The text as a stream buffer, read in place (tinyobjloader reads a stream).
struct ViewBuffer : std::streambuf {
  explicit ViewBuffer(std::string_view text) {
    char* p = const_cast<char*>(text.data());  // only ever read
    setg(p, p, p + text.size());
  }
};
}  // namespace

Mesh parse_obj(std::string_view text, const std::string& name, std::size_t max_triangles, std::string_view materials) {
  check_obj_text(name, text, max_triangles);
  ViewBuffer obj_buffer(text), mtl_buffer(materials);
  std::istream obj(&obj_buffer), mtl(&mtl_buffer);
  tinyobj::MaterialStreamReader materials_reader(mtl);  // every library mtllib named, read beside the file
  struct {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warning, error;
  } reader;
  if (!tinyobj::LoadObj(&reader.attrib, &reader.shapes, &reader.materials, &reader.warning, &reader.error, &obj, &materials_reader,
                        /*triangulate=*/true, /*default_vcols_fallback=*/false)) {  // check_obj_text should have caught it first
    std::string why = reader.error;
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    throw MeshError(name + ": not a valid OBJ file (tinyobjloader: " + (why.empty() ? "no reason given" : why) + ")");
  }
  const tinyobj::attrib_t& attrib = reader.attrib;
  // Every corner has a normal or none does (check_obj_text): the first one says which.
  bool has_normals = false;
  for (const auto& shape : reader.shapes)
    if (!shape.mesh.indices.empty()) {
      has_normals = shape.mesh.indices.front().normal_index >= 0;
      break;
    }
  Mesh mesh;
  // One output vertex per distinct (position, normal, uv) index triple, in first-use order:
  // the triples of a position are a chain from its first (`first`, then `next`).
  struct Seen {
    std::array<int, 4> key;  // position, normal, uv, material
    std::uint32_t out, next;
  };
  // A face's colour: its material's diffuse colour (Kd), clamped to [0, 1]; faces of no
  // material (or of a name no library defines) a light grey, where any face has one.
  const auto& mats = reader.materials;
  bool colored = false;
  for (const auto& shape : reader.shapes)
    for (int id : shape.mesh.material_ids) colored = colored || (id >= 0 && std::size_t(id) < mats.size());
  const auto face_color = [&](int id) {
    if (id < 0 || std::size_t(id) >= mats.size()) return Vec3f{0.8f, 0.8f, 0.8f};
    const auto c = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.8f; };
    return Vec3f{c(mats[std::size_t(id)].diffuse[0]), c(mats[std::size_t(id)].diffuse[1]), c(mats[std::size_t(id)].diffuse[2])};
  };
  std::vector<Seen> seen;
  std::vector<std::uint32_t> first(attrib.vertices.size() / 3, UINT32_MAX);
  std::size_t corners = 0;
  for (const auto& shape : reader.shapes) corners += shape.mesh.indices.size();
  mesh.triangles.reserve(corners / 3), seen.reserve(std::min(corners, first.size() + first.size() / 4));
  bool any_uv = false;
  for (const auto& shape : reader.shapes) {
    const auto& idx = shape.mesh.indices;
    for (std::size_t f = 0; f + 2 < idx.size(); f += 3) {
      const int material = colored && f / 3 < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f / 3] : -1;
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& i = idx[f + std::size_t(k)];
        if (i.vertex_index < 0 || std::size_t(i.vertex_index) >= first.size())
          throw MeshError(name + ": face " + std::to_string(f / 3 + 1) + " uses a vertex that does not exist");
        if (has_normals && (i.normal_index < 0 || std::size_t(i.normal_index) * 3 >= attrib.normals.size()))
          throw MeshError(name + ": face " + std::to_string(f / 3 + 1) + " has no valid normal index");
        const std::array<int, 4> key{i.vertex_index, has_normals ? i.normal_index : -1, i.texcoord_index, material};
        std::uint32_t out = UINT32_MAX;
        std::uint32_t* link = &first[std::size_t(i.vertex_index)];
        for (; *link != UINT32_MAX; link = &seen[*link].next)
          if (seen[*link].key == key) {
            out = seen[*link].out;
            break;
          }
        if (out == UINT32_MAX) {
          out = std::uint32_t(mesh.positions.size());
          const float* p = &attrib.vertices[std::size_t(i.vertex_index) * 3];
          mesh.positions.push_back({p[0], p[1], p[2]});
          if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            throw MeshError(name + ": vertex " + std::to_string(i.vertex_index + 1) + " is not finite");
          if (has_normals) {
            const float* n = &attrib.normals[std::size_t(i.normal_index) * 3];
            mesh.normals.push_back(normalize(Vec3f{n[0], n[1], n[2]}));
          }
          Vec2f uv{};
          if (i.texcoord_index >= 0 && std::size_t(i.texcoord_index) * 2 + 1 < attrib.texcoords.size()) {
            uv = {attrib.texcoords[std::size_t(i.texcoord_index) * 2], attrib.texcoords[std::size_t(i.texcoord_index) * 2 + 1]};
            any_uv = true;
          }
          mesh.uvs.push_back(uv);
          if (colored) mesh.colors.push_back(face_color(material));
          *link = std::uint32_t(seen.size());
          seen.push_back({key, out, UINT32_MAX});
        }
        tri[std::size_t(k)] = out;
      }
      mesh.triangles.push_back(tri);
    }
  }
  if (mesh.triangles.empty()) throw MeshError(name + ": the file has no faces");
  if (!any_uv) mesh.uvs.clear();
  if (!has_normals) compute_normals(mesh);
  mesh.validate();
  return mesh;
}

}  // namespace kaiten

namespace kaiten {

std::string obj_text(const Mesh& mesh) {
  std::string text = "# kaiten bench: " + std::to_string(mesh.triangle_count()) + " triangles\n";
  char line[128];
  for (const Vec3f& p : mesh.positions) text.append(line, std::size_t(std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x, p.y, p.z)));
  for (const Vec3f& n : mesh.normals) text.append(line, std::size_t(std::snprintf(line, sizeof line, "vn %.9g %.9g %.9g\n", n.x, n.y, n.z)));
  for (const auto& t : mesh.triangles)
    text.append(line, std::size_t(std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1)));
  return text;
}

}  // namespace kaiten
