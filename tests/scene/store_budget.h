// Loading a mesh or NFF file from disk under a chosen store budget (ReadLimits::
// store_budget_bytes): 0 validates every file before storing it, UINT64_MAX never does, so a
// test can check that both paths give the same bytes: the same error, or the same mesh.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include "scene/mesh_file.h"
#include "scene/nff_loader.h"
#include "scene/source_file.h"

namespace store_budget {

inline constexpr std::uint64_t kAlways = 0;  // validate every file first
inline constexpr std::uint64_t kNever = UINT64_MAX;

// Everything a mesh gives, as text, so that two loads compare with one CHECK_EQ.
inline std::string dump(const rt::MeshData& m) {
  std::ostringstream out;
  out.precision(17);
  for (const rt::Point3& p : m.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const rt::Vec3& n : m.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
  for (const rt::Color& c : m.colors) out << "c " << c.x << ' ' << c.y << ' ' << c.z << '\n';
  for (const rt::MeshTriangle& t : m.triangles) {
    out << "f";
    for (int k = 0; k < 3; ++k) out << ' ' << t.v[k] << '/' << t.n[k];
    out << " part " << t.part << " material " << t.material << '\n';
  }
  for (const std::string& name : m.part_names) out << "part '" << name << "'\n";
  for (const std::string& name : m.material_names) out << "material '" << name << "'\n";
  return out.str();
}

inline std::string dump(const rt::MeshFile& f) {
  std::string out = dump(f.data);
  for (const rt::ParseError& w : f.warnings) out += "warning " + w.to_string() + "\n";
  return out;
}

inline std::string dump(const rt::NffScene& nff) {
  std::ostringstream out;
  out << nff.scene.nodes.size() << " nodes, " << nff.primitives << " primitives\n";
  for (const rt::SceneNode& node : nff.scene.nodes) {
    out << node.name << ' ' << (node.shape ? node.shape->triangle_count() : 0) << '\n';
  }
  for (const rt::ParseError& w : nff.warnings) out << "warning " << w.to_string() << '\n';
  return out.str();
}

template <typename T>
std::string dump(const std::variant<T, rt::ParseError>& result) {
  if (const auto* e = std::get_if<rt::ParseError>(&result)) return "error " + e->to_string();
  return dump(std::get<T>(result));
}

// The file at `path` (its format by its name, else by its bytes, as `rayterm FILE` tells it),
// read in chunks of `chunk` bytes under `budget`; `stores`, when given, counts the storing
// passes begun (ReadLimits::on_store); `max_bytes` is the file cap (ReadLimits::max_bytes).
inline std::string load(const std::string& path, std::uint64_t budget,
                        std::size_t chunk = rt::kReadChunkBytes, int* stores = nullptr,
                        std::uint64_t max_bytes = rt::kMaxFileBytes) {
  rt::ReadLimits limits = rt::read_limits(path);
  limits.store_budget_bytes = budget;
  limits.max_bytes = max_bytes;
  limits.chunk_bytes = chunk;
  if (stores) limits.on_store = [stores] { ++*stores; };
  auto opened = rt::SourceStream::open(path, "file", limits);
  if (auto* e = std::get_if<rt::ParseError>(&opened)) return "error " + e->to_string();
  rt::SourceStream& in = std::get<rt::SourceStream>(opened);
  if (rt::format_from_name(path) == rt::FileFormat::Nff) return dump(rt::load_nff(in, 1, path));
  auto found = rt::mesh_format(in);
  if (auto* e = std::get_if<rt::ParseError>(&found)) return "error " + e->to_string();
  return dump(rt::load_mesh_stream(in, *std::get<rt::SniffedFormat>(found).format, path));
}

// `bytes` written to a temporary file `name` and loaded as above. The temporary folder is the
// test run's own (the harness's main makes one and points TMPDIR at it), so concurrent runs
// never share a name; the name stays fixed so that two loads' messages compare equal.
inline std::string load_bytes(const std::string& name, const std::string& bytes,
                              std::uint64_t budget, std::size_t chunk = rt::kReadChunkBytes,
                              int* stores = nullptr) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  std::string result = load(path, budget, chunk, stores);
  std::filesystem::remove(path);
  return result;
}

}  // namespace store_budget
