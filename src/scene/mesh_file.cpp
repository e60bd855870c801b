// Which format a file is in, and the per-format mesh readers behind one call.
#include "scene/mesh_file.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <unordered_map>
#include <utility>

#include "scene/keywords.h"
#include "scene/limits.h"
#include "scene/obj_loader.h"
#include "scene/ply_loader.h"
#include "scene/stl_loader.h"
#include "scene/warning_tally.h"
#include "scene/quote.h"

namespace rt {

namespace {

struct Extension {
  std::string_view name;  // lower case, with its dot
  FileFormat format;
};

// The extensions rayterm knows, in the order messages list them.
constexpr Extension kExtensions[] = {
    {".scene", FileFormat::Scene},
    {".obj", FileFormat::Obj},
    {".stl", FileFormat::Stl},
    {".ply", FileFormat::Ply},
    {".nff", FileFormat::Nff},
};

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v'; }

// The first word of the first line that is neither blank nor a `#` comment, or "". A byte
// order mark is skipped at the start of a file only (`file_start`).
std::string_view first_word(std::string_view text, bool file_start = true) {
  if (file_start && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i < text.size() && text[i] == '#') {
      i = std::min(text.find('\n', i), text.size());
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !is_space(text[j]) && text[j] != '#') ++j;
    return text.substr(i, j - i);
  }
  return {};
}

bool is_scene_keyword(std::string_view word) {
  const auto rows = keyword_table();
  return std::any_of(rows.begin(), rows.end(),
                     [&](const KeywordRow& row) { return row.keyword == word; });
}

bool is_obj_statement(std::string_view word) {
  constexpr std::string_view kWords[] = {"v", "vn", "vt", "f", "o", "g", "s", "usemtl", "mtllib"};
  return std::find(std::begin(kWords), std::end(kWords), word) != std::end(kWords);
}

}  // namespace

std::optional<FileFormat> format_from_name(std::string_view path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) {
    return std::nullopt;
  }
  const std::string extension = lower(path.substr(dot));
  for (const Extension& e : kExtensions) {
    if (e.name == extension) return e.format;
  }
  return std::nullopt;
}

namespace {

// format_from_content after the binary STL: by the first bytes and the first word.
std::optional<FileFormat> format_from_words(std::string_view bytes, bool file_start) {
  // A PLY's magic line is its first: not one after comment lines dropped while sniffing.
  if (file_start && (bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n"))) {
    return FileFormat::Ply;
  }
  const std::string_view word = first_word(bytes, file_start);
  // Nothing but blanks and comments: an empty scene, as it always was.
  if (word.empty() || is_scene_keyword(word)) return FileFormat::Scene;
  if (is_obj_statement(word)) return FileFormat::Obj;
  if (word == "solid") return FileFormat::Stl;
  return std::nullopt;
}

// Whether `prefix` holds the whole first word of the file: one follows it in the prefix.
// A byte-order mark is skipped only at the file's start (`file_start`): after lines dropped
// while sniffing, those bytes are a word, and the line holding them is not dropped.
bool first_word_whole(std::string_view prefix, bool file_start) {
  const std::string_view word = first_word(prefix, file_start);
  return !word.empty() && word.data() + word.size() < prefix.data() + prefix.size();
}

constexpr std::size_t kStlHeadBytes = 84;  // a binary STL's header and triangle count
constexpr std::uint64_t kStlRecordBytes = 50;  // one triangle of a binary STL

}  // namespace

std::optional<FileFormat> format_from_content(std::string_view bytes) {
  // Binary formats first: a binary STL's header may begin with "solid".
  if (is_binary_stl(bytes)) return FileFormat::Stl;
  return format_from_words(bytes, true);
}

std::variant<SniffedFormat, ParseError> format_from_stream(SourceStream& in) {
  std::string prefix;
  bool more = in.read(prefix, kStlHeadBytes) == kStlHeadBytes;
  if (in.error()) return *in.error();
  // An empty binary STL from a pipe (a header counting no triangle, and no byte after it) is
  // told apart by looking one byte further; the byte, if any, is handed back with the rest.
  bool empty_stl = false;
  if (more && !in.size() && is_binary_stl(prefix, kStlHeadBytes)) {
    empty_stl = in.at_end(prefix);
    if (in.error()) return *in.error();
  }
  // A pipe that may be a binary STL is held whole (under the caps), then told apart by its
  // size as a regular file is: one shorter or longer than its count gives is not one. Whole,
  // not as far as the count: a text reader after it may need two passes (load_obj), and a
  // pipe is held once. The bytes read are handed back first, so that a rewind comes back to
  // the first byte, and read again from there.
  if (more && !in.size() && !empty_stl && may_be_binary_stl(prefix)) {
    // Not held when the first bytes already say enough: a foreign byte-order mark is refused,
    // and a count over the triangle cap goes to the STL reader, which refuses it at its count
    // (no text has such bytes 80-83: the last is 0, 1 or 2). Holding would read on to the end
    // of the pipe, up to 2 GiB, first.
    auto marked = skip_byte_order_mark(prefix, in.path());
    if (auto* e = std::get_if<ParseError>(&marked)) return std::move(*e);
    if (binary_stl_size(prefix) > kStlHeadBytes + kStlRecordBytes * std::uint64_t{kMaxTriangles}) {
      in.put_back(std::move(prefix));
      return SniffedFormat{FileFormat::Stl, 1};
    }
    const std::size_t looked_at = prefix.size();
    in.put_back(std::exchange(prefix, std::string()));
    if (!in.hold()) return *in.error();
    in.read(prefix, looked_at);
  }
  // A foreign byte-order mark is refused before anything else, as a whole read of text did.
  auto checked = skip_byte_order_mark(prefix, in.path());
  if (auto* e = std::get_if<ParseError>(&checked)) return std::move(*e);
  // The binary formats by their first bytes, before any line is counted (a file of a name
  // that says nothing counts its lines only from here, read_limits): a binary STL by its
  // header and count (and the size when known), a PLY by its first line.
  const bool binary_stl = empty_stl || (more && in.size() && is_binary_stl(prefix, *in.size()));
  if (binary_stl || prefix.starts_with("ply\n") || prefix.starts_with("ply\r\n")) {
    in.put_back(std::move(prefix));
    return SniffedFormat{binary_stl ? FileFormat::Stl : FileFormat::Ply, 1};
  }
  // Text from here on: the caps count what was read, then every chunk.
  if (!in.count_lines(std::get<std::string_view>(checked))) return *in.error();
  // Read on to the end of the first word. Every whole line before it is blank or a comment:
  // past a chunk of them, they are counted and dropped.
  int dropped = 0;
  while (more && !first_word_whole(prefix, dropped == 0)) {
    const std::size_t newline = prefix.rfind('\n');
    if (prefix.size() > in.chunk_bytes() && newline != std::string::npos) {
      dropped += static_cast<int>(std::count(prefix.begin(), prefix.begin() + newline + 1, '\n'));
      prefix.erase(0, newline + 1);
    }
    more = in.read(prefix, in.chunk_bytes()) == in.chunk_bytes();
    if (in.error()) return *in.error();
  }
  const std::optional<FileFormat> format = format_from_words(prefix, dropped == 0);
  if (dropped == 0 || format == FileFormat::Scene || format == FileFormat::Nff) {
    in.put_back(std::move(prefix));
    return SniffedFormat{format, 1 + dropped};
  }
  in.put_back(std::move(prefix));
  in.put_back_newlines(static_cast<std::size_t>(dropped));
  return SniffedFormat{format, 1};
}

FileFormat mesh_format(std::string_view path, std::string_view bytes) {
  std::optional<FileFormat> format = format_from_name(path);
  if (!format || *format == FileFormat::Scene) format = format_from_content(bytes);
  return format && *format != FileFormat::Scene ? *format : FileFormat::Obj;
}

std::variant<SniffedFormat, ParseError> mesh_format(SourceStream& in) {
  const std::optional<FileFormat> named = format_from_name(in.path());
  if (named && *named != FileFormat::Scene) return SniffedFormat{named, 1};
  auto found = format_from_stream(in);
  if (auto* e = std::get_if<ParseError>(&found)) return std::move(*e);
  SniffedFormat sniffed = std::get<SniffedFormat>(found);
  if (sniffed.format && *sniffed.format != FileFormat::Scene) return sniffed;
  // Read as OBJ: the blank and comment lines dropped while looking come back as empty lines.
  in.put_back_newlines(static_cast<std::size_t>(sniffed.first_line - 1));
  return SniffedFormat{FileFormat::Obj, 1};
}

ReadLimits read_limits(std::string_view path) {
  const std::optional<FileFormat> format = format_from_name(path);
  ReadLimits limits;
  if (!format || format == FileFormat::Stl || format == FileFormat::Ply) limits.lines_later = true;
  return limits;
}

std::string format_list() {
  std::string list;
  const std::size_t n = std::size(kExtensions);
  for (std::size_t k = 0; k < n; ++k) {
    list.append(k == 0 ? "a " : k + 1 == n ? " or " : ", ").append(kExtensions[k].name);
  }
  return list + " file";
}

std::variant<MeshFile, ParseError> parse_mesh_file(std::string_view bytes, FileFormat format,
                                                   const std::string& file_name) {
  if (format == FileFormat::Obj) {
    auto obj = parse_obj_model(bytes, file_name);
    if (auto* e = std::get_if<ParseError>(&obj)) return std::move(*e);
    ObjModel& m = std::get<ObjModel>(obj);
    return MeshFile{std::move(m.mesh), std::move(m.materials), std::move(m.first_use),
                    std::move(m.warnings)};
  }
  auto mesh = parse_mesh(bytes, format, file_name);
  if (auto* e = std::get_if<ParseError>(&mesh)) return std::move(*e);
  return MeshFile{std::get<MeshData>(std::move(mesh)), {}, {}, {}};
}

std::variant<MeshFile, ParseError> load_mesh_stream(SourceStream& in, FileFormat format,
                                                    const std::string& path, bool* read_failed,
                                                    bool material_files) {
  if (format == FileFormat::Obj) {
    ObjCaps caps;
    caps.material_files = material_files;
    auto obj = load_obj(in, path, caps, read_failed);
    if (auto* e = std::get_if<ParseError>(&obj)) return std::move(*e);
    ObjModel& m = std::get<ObjModel>(obj);
    return MeshFile{std::move(m.mesh), std::move(m.materials), std::move(m.first_use),
                    std::move(m.warnings)};
  }
  if (format == FileFormat::Stl || format == FileFormat::Ply) {
    auto mesh = format == FileFormat::Stl ? load_stl(in, path) : load_ply(in, path);
    // The reading failed when the error returned is the stream's own: a reader that stops at a
    // parse error in the lines before a cap (LineBlocks hands those out first) has its own.
    auto* e = std::get_if<ParseError>(&mesh);
    if (read_failed) {
      *read_failed = e && in.error() && e->to_string() == in.error()->to_string();
    }
    if (e) return std::move(*e);
    return MeshFile{std::get<MeshData>(std::move(mesh)), {}, {}, {}};
  }
  if (read_failed) *read_failed = false;
  return parse_mesh_file({}, format, path);  // NFF or a scene: the message saying so
}

std::optional<std::variant<MeshFile, ParseError>> load_streamed_mesh_file(
    const std::string& path, std::string_view what, const ReadProgress& progress, bool& read_failed,
    const ReadLimits* limits, bool material_files) {
  const std::optional<FileFormat> format = format_from_name(path);
  if (format != FileFormat::Obj && format != FileFormat::Stl && format != FileFormat::Ply) {
    return std::nullopt;
  }
  read_failed = true;
  auto opened = SourceStream::open(path, what, limits ? *limits : read_limits(path), progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  return load_mesh_stream(std::get<SourceStream>(opened), *format, path, &read_failed,
                          material_files);
}

std::vector<int> face_materials(const MeshData& data, const MeshFile& file,
                                std::vector<Material>& materials,
                                const Material& base, int fallback,
                                const std::function<std::optional<int>(const std::string&)>& known,
                                std::string_view where, std::vector<ParseError>& warnings) {
  const std::vector<std::string>& names = data.material_names;
  std::vector<int> by_name(names.size(), fallback);
  WarningTally undefined;
  for (std::size_t i = 1; i < names.size(); ++i) {
    if (const std::optional<int> index = known ? known(names[i]) : std::nullopt) {
      by_name[i] = *index;
    } else if (i < file.materials.size() && file.materials[i]) {
      by_name[i] = static_cast<int>(materials.size());
      materials.push_back(to_material(*file.materials[i], base));
    } else if (i < file.first_use.size() && undefined.list(file.first_use[i])) {
      warnings.push_back(
          {file.first_use[i], "usemtl " + quoted_word(names[i]) + ": no material of that name " +
                                  std::string(where) + ", so its faces get the default one"});
    }
  }
  undefined.finish(warnings, "usemtl names with no material of that name");
  std::vector<int> faces(data.triangles.size());
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f] = by_name[data.triangles[f].material];
  return faces;
}

std::variant<MeshData, ParseError> parse_mesh(std::string_view bytes, FileFormat format,
                                              const std::string& file_name) {
  switch (format) {
    case FileFormat::Obj:
      return parse_obj(bytes, file_name);
    case FileFormat::Stl:
      return parse_stl(bytes, file_name);
    case FileFormat::Ply:
      return parse_ply(bytes, file_name);
    case FileFormat::Nff:
      return ParseError{{file_name, 1, 1},
                        "an NFF file is a whole scene (view, lights, shapes), not a mesh: open "
                        "it as rayterm FILE.nff"};
    case FileFormat::Scene:
      break;
  }
  return ParseError{{file_name, 1, 1}, "not a mesh file"};
}

void weld_vertices(MeshData& mesh) {
  struct PositionHash {
    std::size_t operator()(const Point3& p) const {
      const std::hash<double> h;
      return h(p.x) ^ (h(p.y) * 0x9e3779b97f4a7c15ull) ^ (h(p.z) * 0xc2b2ae3d27d4eb4full);
    }
  };
  std::unordered_map<Point3, std::uint32_t, PositionHash> index;
  index.reserve(mesh.positions.size());
  std::vector<Point3> kept;
  std::vector<Color> kept_colors;  // a merged vertex keeps the colour of its first copy
  std::vector<std::uint32_t> remap(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    // 0.0 and -0.0 are the same point: add 0.0 so both hash alike.
    const Point3 p = mesh.positions[i] + Vec3{0.0, 0.0, 0.0};
    const auto [it, added] = index.try_emplace(p, static_cast<std::uint32_t>(kept.size()));
    if (added) {
      kept.push_back(p);
      if (!mesh.colors.empty()) kept_colors.push_back(mesh.colors[i]);
    }
    remap[i] = it->second;
  }
  for (MeshTriangle& t : mesh.triangles) {
    for (std::uint32_t& v : t.v) v = remap[v];
  }
  mesh.positions = std::move(kept);
  if (!mesh.colors.empty()) mesh.colors = std::move(kept_colors);
}

}  // namespace rt
