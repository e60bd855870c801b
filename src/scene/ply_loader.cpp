// The PLY reader: the header into a list of elements, then each element's records read in
// the order declared, the vertex and face elements into the mesh and the rest skipped.
#include "scene/ply_loader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/bvh.h"
#include "geometry/mesh.h"
#include "scene/block_words.h"
#include "scene/byte_reader.h"
#include "scene/distinct_count.h"
#include "scene/limits.h"
#include "scene/line_blocks.h"
#include "scene/source_file.h"
#include "scene/tokenizer.h"
#include "scene/word_reader.h"
#include "scene/quote.h"

namespace rt {

namespace {

// ---- The header ------------------------------------------------------------------------

enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

struct TypeName {
  std::string_view name;
  PlyType type;
};

constexpr TypeName kTypes[] = {
    {"char", PlyType::Int8},       {"uchar", PlyType::Uint8},    {"short", PlyType::Int16},
    {"ushort", PlyType::Uint16},   {"int", PlyType::Int32},      {"uint", PlyType::Uint32},
    {"float", PlyType::Float32},   {"double", PlyType::Float64}, {"int8", PlyType::Int8},
    {"uint8", PlyType::Uint8},     {"int16", PlyType::Int16},    {"uint16", PlyType::Uint16},
    {"int32", PlyType::Int32},     {"uint32", PlyType::Uint32},  {"float32", PlyType::Float32},
    {"float64", PlyType::Float64},
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct Property {
  std::string name;
  PlyType type = PlyType::Float32;  // the items' type, for a list
  bool is_list = false;
  PlyType count_type = PlyType::Uint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  int line = 0;
  int count_column = 0;  // where the count is, for the caps' messages
};

struct Header {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<Element> elements;
};

// The largest header rayterm reads from a file before its data.
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

ParseError header_too_long(const std::string& file) {
  return ParseError{{file, 1, 1}, "no 'end_header' in the first " +
                                      std::to_string(kMaxHeaderBytes >> 20) +
                                      " MiB, the longest header rayterm reads"};
}

// Reads the header's lines, leaving `in` at the start of the data. A header that does not
// end within kMaxHeaderBytes is refused as its bytes pass the cap, whatever its lines.
class HeaderReader {
 public:
  HeaderReader(WordReader& in, const std::string& file) : in_(in), file_(file) {}
  std::variant<Header, ParseError> run();
  // Whether run() failed only for want of more lines ("the file ends inside the header").
  bool ran_out() const { return ran_out_; }

 private:
  ParseError error_at(const Word& w, const std::string& message) const {
    return {{file_, w.line, w.column}, message};
  }
  // Whether the bytes read so far pass kMaxHeaderBytes.
  bool past_cap() const { return in_.offset() > kMaxHeaderBytes; }
  std::optional<Word> word_on_line(const Word& keyword);
  std::optional<ParseError> format(const Word& keyword);
  std::optional<ParseError> element(const Word& keyword);
  std::optional<ParseError> property(const Word& keyword);
  std::variant<PlyType, ParseError> type(const Word& keyword);

  WordReader& in_;
  const std::string& file_;
  Header header_;
  bool has_format_ = false;
  bool ran_out_ = false;
};

// The next word if it is on the keyword's line.
std::optional<Word> HeaderReader::word_on_line(const Word& keyword) {
  WordReader peek = in_;
  const std::optional<Word> w = peek.next();
  if (!w || w->line != keyword.line) return std::nullopt;
  in_ = peek;
  return w;
}

std::variant<PlyType, ParseError> HeaderReader::type(const Word& keyword) {
  const std::optional<Word> w = word_on_line(keyword);
  if (!w) return error_at(keyword, "'property' needs a type and a name");
  for (const TypeName& t : kTypes) {
    if (t.name == w->text) return t.type;
  }
  return error_at(*w, "unknown property type " + quoted_word(w->text) +
                          " (expected char, uchar, short, ushort, int, uint, float, double or "
                          "int8 … float64)");
}

std::optional<ParseError> HeaderReader::format(const Word& keyword) {
  const std::optional<Word> w = word_on_line(keyword);
  if (!w)
    return error_at(keyword, "'format' needs ascii, binary_little_endian or binary_big_endian");
  if (w->text == "ascii") {
    header_.format = PlyFormat::Ascii;
  } else if (w->text == "binary_little_endian") {
    header_.format = PlyFormat::BinaryLittle;
  } else if (w->text == "binary_big_endian") {
    header_.format = PlyFormat::BinaryBig;
  } else {
    return error_at(*w, "unknown format " + quoted_word(w->text) +
                            " (expected ascii, binary_little_endian or binary_big_endian)");
  }
  in_.rest_of_line();  // the version, 1.0
  has_format_ = true;
  return std::nullopt;
}

std::optional<ParseError> HeaderReader::element(const Word& keyword) {
  const std::optional<Word> name = word_on_line(keyword);
  const std::optional<Word> count = name ? word_on_line(keyword) : std::nullopt;
  if (!count) return error_at(keyword, "'element' needs a name and a count");
  const ParsedNumber n = parse_number(count->text);
  if (n.status != NumberStatus::Ok || n.value < 0 || n.value != std::floor(n.value) ||
      n.value > 4294967295.0) {
    return error_at(*count, "bad element count " + quoted_word(count->text));
  }
  header_.elements.push_back({std::string(name->text),
                              static_cast<std::uint64_t>(n.value),
                              {},
                              keyword.line,
                              count->column});
  return std::nullopt;
}

std::optional<ParseError> HeaderReader::property(const Word& keyword) {
  if (header_.elements.empty()) return error_at(keyword, "'property' before any 'element'");
  Property p;
  WordReader peek = in_;
  const std::optional<Word> first = peek.next();
  if (first && first->line == keyword.line && first->text == "list") {
    in_ = peek;
    p.is_list = true;
    const auto count_type = type(keyword);
    if (auto* e = std::get_if<ParseError>(&count_type)) return *e;
    p.count_type = std::get<PlyType>(count_type);
    if (p.count_type == PlyType::Float32 || p.count_type == PlyType::Float64) {
      return error_at(keyword, "a list's count must be of an integer type");
    }
  }
  const auto item_type = type(keyword);
  if (auto* e = std::get_if<ParseError>(&item_type)) return *e;
  p.type = std::get<PlyType>(item_type);
  const std::optional<Word> name = word_on_line(keyword);
  if (!name) return error_at(keyword, "'property' needs a name after its type");
  p.name = std::string(name->text);
  header_.elements.back().properties.push_back(p);
  return std::nullopt;
}

std::variant<Header, ParseError> HeaderReader::run() {
  const std::optional<Word> magic = in_.next();
  if (!magic || magic->text != "ply" || magic->line != 1) {
    return ParseError{{file_, 1, 1}, "not a PLY file (the first line must be 'ply')"};
  }
  in_.rest_of_line();
  for (std::optional<Word> w = in_.next(); w; w = in_.next()) {
    if (past_cap()) return header_too_long(file_);
    std::optional<ParseError> e;
    if (w->text == "end_header") {
      if (!has_format_) return error_at(*w, "'end_header' before any 'format' line");
      in_.rest_of_line();
      if (past_cap()) return header_too_long(file_);
      return std::move(header_);
    }
    if (w->text == "comment" || w->text == "obj_info") {
      in_.rest_of_line();
    } else if (w->text == "format") {
      e = format(*w);
    } else if (w->text == "element") {
      e = element(*w);
    } else if (w->text == "property") {
      e = property(*w);
    } else {
      return error_at(*w, "unknown header line " + quoted_word(w->text));
    }
    if (e) return *e;
    if (const std::optional<Word> extra = word_on_line(*w)) {
      return error_at(*extra, "unexpected " + quoted_word(extra->text) + " at the end of the line");
    }
  }
  if (past_cap()) return header_too_long(file_);
  ran_out_ = true;
  return ParseError{{file_, in_.line(), in_.column()},
                    "the file ends inside the header (no 'end_header')"};
}

// ---- The data --------------------------------------------------------------------------

// The binary data, all in memory or read from a file a chunk at a time: a window on the
// bytes, refilled from the file when a read needs more than it holds. Offsets count from the
// start of the bytes (after a byte-order mark), wherever the window stands.
class DataBytes {
 public:
  DataBytes(std::string_view bytes, std::size_t offset) : view_(bytes), pos_(offset) {}
  DataBytes(SourceStream& in, std::string read, std::size_t offset)
      : in_(&in), buffer_(std::move(read)), view_(buffer_), pos_(offset) {}
  DataBytes(const DataBytes&) = delete;
  DataBytes& operator=(const DataBytes&) = delete;

  std::size_t offset() const { return base_ + pos_; }
  // The bytes in the window not read yet.
  std::string_view rest() const { return view_.substr(std::min(pos_, view_.size())); }

  // Whether `n` bytes are in the window, reading more from the file when they are not.
  bool ensure(std::size_t n) {
    if (rest().size() >= n) return true;
    if (!in_ || in_->error()) return false;
    // The bytes read are dropped; the rest stays, and a chunk more (or what n needs) comes.
    buffer_.erase(0, std::min(pos_, buffer_.size()));
    base_ += pos_;
    pos_ = 0;
    in_->read(buffer_, std::max(n - buffer_.size(), in_->chunk_bytes()));
    view_ = buffer_;
    return buffer_.size() >= n;
  }
  // Moves past n bytes; false (and nothing moved) when fewer are left.
  bool skip(std::size_t n) {
    if (!ensure(n)) return false;
    pos_ += n;
    return true;
  }
  template <class T>
  bool read(ByteOrder order, T& out) {
    if (!ensure(sizeof(T))) return false;
    ByteReader(view_, pos_).read(order, out);
    pos_ += sizeof(T);
    return true;
  }

 private:
  SourceStream* in_ = nullptr;
  std::string buffer_;
  std::string_view view_;
  std::size_t pos_ = 0;
  std::size_t base_ = 0;  // the offset of view_[0]
};

// The values of the data, one at a time, as text words or as binary numbers.
class DataReader {
 public:
  // Binary data in memory, from `offset` on.
  DataReader(std::string_view bytes, std::size_t offset, PlyFormat format, const std::string& file)
      : bytes_(bytes, offset), format_(format), file_(file) {}
  // Binary data from a file: `read` holds the bytes read so far, the data from `offset` on.
  DataReader(SourceStream& in, std::string read, std::size_t offset, PlyFormat format,
             const std::string& file)
      : bytes_(in, std::move(read), offset), format_(format), file_(file) {}
  // ASCII data, in memory or from a file, as words.
  DataReader(BlockWords& words, const std::string& file)
      : words_(&words), bytes_(std::string_view{}, 0), format_(PlyFormat::Ascii), file_(file) {}

  // The next value, of the given type, converted to double.
  std::optional<ParseError> value(PlyType type, double& out) {
    if (format_ == PlyFormat::Ascii) return text_value(out);
    const std::size_t at = bytes_.offset();
    const ByteOrder order = format_ == PlyFormat::BinaryLittle ? ByteOrder::Little : ByteOrder::Big;
    bool ok = false;
    switch (type) {
      case PlyType::Int8:
        ok = binary<std::int8_t>(order, out);
        break;
      case PlyType::Uint8:
        ok = binary<std::uint8_t>(order, out);
        break;
      case PlyType::Int16:
        ok = binary<std::int16_t>(order, out);
        break;
      case PlyType::Uint16:
        ok = binary<std::uint16_t>(order, out);
        break;
      case PlyType::Int32:
        ok = binary<std::int32_t>(order, out);
        break;
      case PlyType::Uint32:
        ok = binary<std::uint32_t>(order, out);
        break;
      case PlyType::Float32:
        ok = binary<float>(order, out);
        break;
      case PlyType::Float64:
        ok = binary<double>(order, out);
        break;
    }
    if (!ok) return error_here(at, "the file ends inside the data");
    return std::nullopt;
  }

  // The binary data not read yet that is in memory, and its byte order; empty for an ASCII
  // file. A fast path decodes whole records from it and then moves past them with skip().
  std::string_view binary_rest() const {
    return format_ == PlyFormat::Ascii ? std::string_view{} : bytes_.rest();
  }
  bool native_order() const {
    return (format_ == PlyFormat::BinaryLittle) == (std::endian::native == std::endian::little);
  }
  void skip(std::size_t n) { bytes_.skip(n); }

  // Where the value just read started: for the messages about it.
  ParseError error(const std::string& message) const {
    if (format_ == PlyFormat::Ascii) return {{file_, last_.line, last_.column}, message};
    return error_here(last_offset_, message);
  }

 private:
  template <class T>
  bool binary(ByteOrder order, double& out) {
    last_offset_ = bytes_.offset();
    T v{};
    if (!bytes_.read(order, v)) return false;
    out = static_cast<double>(v);
    return true;
  }

  std::optional<ParseError> text_value(double& out) {
    const std::optional<Word> w = words_->next();
    if (!w)
      return ParseError{{file_, words_->line(), words_->column()}, "the file ends inside the data"};
    last_ = *w;
    const ParsedNumber n = parse_number(w->text);
    if (n.status == NumberStatus::NotANumber) return error("bad number " + quoted_word(w->text));
    out = n.status == NumberStatus::Ok ? n.value : HUGE_VAL;
    return std::nullopt;
  }

  ParseError error_here(std::size_t offset, const std::string& message) const {
    return {{file_, 1, 1}, "at byte " + std::to_string(offset) + ": " + message};
  }

  BlockWords* words_ = nullptr;  // ASCII data only
  DataBytes bytes_;
  PlyFormat format_;
  const std::string& file_;
  Word last_;
  std::size_t last_offset_ = 0;
};

// A value as the messages show it: whole numbers without a fraction.
std::string number_text(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return std::to_string(v);
}

// Which of an element's properties hold what the mesh uses: their indices, or -1.
struct VertexLayout {
  int xyz[3] = {-1, -1, -1};
  int normal[3] = {-1, -1, -1};
  int color[3] = {-1, -1, -1};
};

// The names PLY writers give a vertex colour's channels, most common first.
constexpr std::string_view kColorNames[][3] = {
    {"red", "green", "blue"}, {"r", "g", "b"}, {"diffuse_red", "diffuse_green", "diffuse_blue"}};

// A colour channel as a fraction: float types as written, 16-bit integers of 65535, other
// integers of 255 (uchar, the usual type, and the int some writers use for it). The values
// are taken as they are, as OBJ's `v x y z r g b` colours are; negative and non-finite ones
// count as 0.
double color_channel(PlyType type, double v) {
  if (type == PlyType::Uint16 || type == PlyType::Int16) {
    v /= 65535.0;
  } else if (type != PlyType::Float32 && type != PlyType::Float64) {
    v /= 255.0;
  }
  return std::isfinite(v) && v > 0.0 ? v : 0.0;
}

// ---- Fixed-size binary records ---------------------------------------------------------
//
// Most binary files hold vertices of scalars only and faces of one list of three indices:
// records of one fixed size, decoded here straight from the bytes. These paths stop at the
// first record they cannot take as it is (a coordinate out of range, a face that is not a
// triangle, an index out of range, too few bytes left) and leave the rest to the general
// path, which reads value by value and reports any error at the same byte as before.

std::size_t type_size(PlyType type) {
  switch (type) {
    case PlyType::Int8:
    case PlyType::Uint8:
      return 1;
    case PlyType::Int16:
    case PlyType::Uint16:
      return 2;
    case PlyType::Int32:
    case PlyType::Uint32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      break;
  }
  return 8;
}

// A T stored at `at`, in native byte order when `native`, else reversed; of a fixed size, so
// that the copy and the swap compile to a load and a byte swap.
template <class T>
double load(const char* at, bool native) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, at, sizeof(T));
  if (!native) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  T v{};
  std::memcpy(&v, raw, sizeof(T));
  return static_cast<double>(v);
}

// The value of `type` stored at `at`.
double load_value(PlyType type, const char* at, bool native) {
  switch (type) {
    case PlyType::Int8:
      return load<std::int8_t>(at, native);
    case PlyType::Uint8:
      return load<std::uint8_t>(at, native);
    case PlyType::Int16:
      return load<std::int16_t>(at, native);
    case PlyType::Uint16:
      return load<std::uint16_t>(at, native);
    case PlyType::Int32:
      return load<std::int32_t>(at, native);
    case PlyType::Uint32:
      return load<std::uint32_t>(at, native);
    case PlyType::Float32:
      return load<float>(at, native);
    case PlyType::Float64:
      break;
  }
  return load<double>(at, native);
}

// Where each property of a record of scalars starts, and the record's size; nullopt when a
// property is a list (records of varying size).
std::optional<std::vector<std::size_t>> scalar_offsets(const Element& e, std::size_t& size) {
  std::vector<std::size_t> offsets;
  size = 0;
  for (const Property& p : e.properties) {
    if (p.is_list) return std::nullopt;
    offsets.push_back(size);
    size += type_size(p.type);
  }
  return offsets;
}

int find_property(const Element& e, std::string_view name, bool list) {
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    if (e.properties[i].name == name && e.properties[i].is_list == list) return static_cast<int>(i);
  }
  return -1;
}

// The most records of `e` that `bytes` of data can hold (each value takes at least one byte
// in binary, a digit and a blank in ASCII), so that room is made for no more than the file
// holds; unknown bytes (a pipe) give a small start, grown as records come.
std::size_t record_bound(const Element& e, bool ascii, std::optional<std::uint64_t> bytes) {
  std::uint64_t least = 0;
  for (const Property& p : e.properties) {
    least += ascii ? 2 : type_size(p.is_list ? p.count_type : p.type);
  }
  std::uint64_t bound = std::uint64_t{1} << 16;
  if (bytes) bound = least > 0 ? *bytes / least : *bytes;
  return static_cast<std::size_t>(std::min({e.count, bound, std::uint64_t{1} << 24}));
}

// What one pass over the data does (kStoreBudgetBytes): store the mesh, or validate it,
// storing nothing, so that a file refused at its end is refused with nothing stored and with
// the same message (the checks read the counts, never the vectors).
struct PlyPass {
  bool store = true;
  // Triangles a storing pass that was not validated first may make: past them it gives up
  // (PlyMesh::gave_up), to be validated and read again.
  std::uint64_t triangle_budget = UINT64_MAX;
  // The first vertex element's count: a validating pass checks the indices of faces read
  // before the vertices against it, as the storing one does once it has them.
  std::uint64_t declared_vertices = 0;
  // A storing pass's triangles go there, when set (SourceStream::triangle_sink).
  const TriangleSink* sink = nullptr;
  // A storing pass of a mesh that stands in (SourceStream::stands_in, stand_in_pass): it
  // keeps every position, vertex k at k, in `held` when given (else in the mesh), and no
  // normal or colour: its sink folds each triangle from the first, and needs no more.
  bool positions_only = false;
  HeldPositions* held = nullptr;
  // A `smooth on` stand-in's distinct count (SourceStream::distinct_positions): every
  // position the pass keeps is added to it, as it is held, so that it counts what welding
  // leaves of them. Null when the mesh is not welded or does not stand in from the first.
  DistinctCount* distinct = nullptr;
};

class PlyMesh {
 public:
  PlyMesh(DataReader& in, const std::string& file, bool ascii,
          std::optional<std::uint64_t> data_bytes, const PlyPass& pass)
      : in_(in), file_(file), ascii_(ascii), data_bytes_(data_bytes), pass_(pass) {}
  std::optional<ParseError> vertices(const Element& e);
  std::optional<ParseError> faces(const Element& e);
  std::optional<ParseError> skip(const Element& e);
  std::optional<ParseError> finish(const Element& faces);
  MeshData take() { return std::move(mesh_); }
  bool gave_up() const { return gave_up_; }

 private:
  // A validating pass's record of face corners read before the vertices: the first out of
  // the declared count, which the storing pass's finish() would name.
  void note_early_corner(std::uint32_t v) {
    if (!pass_.store && !vertices_read_ && !first_bad_ && v >= pass_.declared_vertices) {
      first_bad_ = v;
    }
  }
  std::optional<ParseError> list_count(const Property& p, std::uint64_t& count);
  std::optional<ParseError> vertex(const Element& e, const VertexLayout& at, bool keep_colors,
                                   std::uint64_t k, std::vector<double>& record);
  std::optional<ParseError> face(const Element& e, int indices,
                                 std::vector<std::uint32_t>& corners);
  std::uint64_t fast_vertices(const Element& e, const VertexLayout& at, bool keep_colors,
                              std::uint64_t left);
  std::uint64_t fast_triangles(const Element& e, std::uint64_t left);
  std::optional<ParseError> polygon(const std::vector<std::uint32_t>& corners);
  bool may_store(std::uint64_t n) const;
  std::size_t room_for(const Element& e) const;
  std::size_t triangle_room(const Element& e) const;
  void add_triangle(const MeshTriangle& t) {
    if (pass_.sink && !vertices_read_) {
      early_.push_back(t.v);
    } else if (pass_.sink) {
      (*pass_.sink)(mesh_, t);
    } else {
      mesh_.triangles.push_back(t);
    }
  }
  void sink_early_triangles();
  void keep_position(const Point3& p) {
    if (pass_.held) {
      pass_.held->push_back(p);
      if (pass_.distinct) pass_.distinct->add(p);
    } else {
      mesh_.positions.push_back(p);
    }
  }

  DataReader& in_;
  const std::string& file_;
  bool ascii_ = false;
  std::optional<std::uint64_t> data_bytes_;  // the size of the data, when known
  PlyPass pass_;
  MeshData mesh_;
  std::uint64_t vertices_ = 0, triangles_ = 0;  // read so far, stored or not
  std::optional<std::uint32_t> first_bad_;
  // A storing pass with a sink, its faces before its vertices: their triangles' corners (all
  // a face gives one), held until the vertices are read, then handed to the sink. Without
  // positions no triangle can be folded; held this way they take 12 bytes, not a
  // MeshTriangle's 32. The room the mesh's triangles would have had, made for them then.
  std::vector<std::array<std::uint32_t, 3>> early_;
  std::size_t early_room_ = 0;
  bool gave_up_ = false;
  bool vertices_read_ = false;
  bool has_normals_ = false;
  bool keep_normals_ = false;  // has_normals_, unless the pass keeps positions only
};

std::optional<ParseError> PlyMesh::list_count(const Property& p, std::uint64_t& count) {
  double n = 0;
  if (auto e = in_.value(p.count_type, n)) return e;
  if (!(n >= 0) || n != std::floor(n) || n > 4294967295.0) {
    return in_.error("bad list length " + number_text(n));
  }
  count = static_cast<std::uint64_t>(n);
  return std::nullopt;
}

std::optional<ParseError> PlyMesh::vertices(const Element& e) {
  VertexLayout at;
  constexpr std::string_view kXyz[] = {"x", "y", "z"}, kNormal[] = {"nx", "ny", "nz"};
  for (int k = 0; k < 3; ++k) {
    at.xyz[k] = find_property(e, kXyz[k], false);
    at.normal[k] = find_property(e, kNormal[k], false);
    if (at.xyz[k] < 0) {
      return ParseError{{file_, e.line, 1},
                        "the vertex element has no property " + quoted_word(kXyz[k])};
    }
  }
  has_normals_ = at.normal[0] >= 0 && at.normal[1] >= 0 && at.normal[2] >= 0;
  keep_normals_ = has_normals_ && !pass_.positions_only;
  // The first naming whose three channels are all there gives the colours.
  for (const auto& names : kColorNames) {
    for (int k = 0; k < 3; ++k) at.color[k] = find_property(e, names[k], false);
    if (at.color[0] >= 0 && at.color[1] >= 0 && at.color[2] >= 0) break;
  }
  const bool keep_colors =
      at.color[0] >= 0 && at.color[1] >= 0 && at.color[2] >= 0 && !pass_.positions_only;
  const std::size_t reserve = pass_.store ? room_for(e) : 0;
  if (pass_.held) {
    pass_.held->reserve(reserve);
  } else {
    mesh_.positions.reserve(reserve);
  }
  if (keep_normals_) mesh_.normals.reserve(reserve);
  if (keep_colors) mesh_.colors.reserve(reserve);
  // Whole records straight from the bytes in memory, and one value by value where they stop
  // (a record across a chunk's end, or one in error).
  std::vector<double> record(e.properties.size());
  for (std::uint64_t k = 0; k < e.count; ++k) {
    k += fast_vertices(e, at, keep_colors, e.count - k);
    if (k == e.count) break;
    if (auto err = vertex(e, at, keep_colors, k, record)) return err;
  }
  vertices_read_ = true;
  return std::nullopt;
}

// Vertex record k, value by value.
std::optional<ParseError> PlyMesh::vertex(const Element& e, const VertexLayout& at,
                                          bool keep_colors, std::uint64_t k,
                                          std::vector<double>& record) {
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    if (p.is_list) {
      std::uint64_t n = 0;
      if (auto err = list_count(p, n)) return err;
      for (double ignored = 0; n > 0; --n) {
        if (auto err = in_.value(p.type, ignored)) return err;
      }
      continue;
    }
    if (auto err = in_.value(p.type, record[i])) return err;
    const bool is_xyz = static_cast<int>(i) == at.xyz[0] || static_cast<int>(i) == at.xyz[1] ||
                        static_cast<int>(i) == at.xyz[2];
    if (is_xyz && !(std::fabs(record[i]) <= Bvh::kMaxCoordinate)) {
      return in_.error("vertex " + std::to_string(k) +
                       ": a coordinate is not finite or beyond ±1e30");
    }
  }
  ++vertices_;
  if (!pass_.store) return std::nullopt;
  keep_position({record[at.xyz[0]], record[at.xyz[1]], record[at.xyz[2]]});
  if (keep_normals_) {
    mesh_.normals.push_back({record[at.normal[0]], record[at.normal[1]], record[at.normal[2]]});
  }
  if (keep_colors) {
    Color c;
    for (int j = 0; j < 3; ++j) {
      const auto i = static_cast<std::size_t>(at.color[j]);
      c[j] = color_channel(e.properties[i].type, record[i]);
    }
    mesh_.colors.push_back(c);
  }
  return std::nullopt;
}

// The leading vertex records decoded as fixed-size records (see above); how many.
std::uint64_t PlyMesh::fast_vertices(const Element& e, const VertexLayout& at, bool keep_colors,
                                     std::uint64_t left) {
  std::size_t size = 0;
  const auto offsets = scalar_offsets(e, size);
  const std::string_view bytes = in_.binary_rest();
  if (!offsets || size == 0 || bytes.empty()) return 0;
  const bool native = in_.native_order();
  const auto value = [&](const char* record, int property) {
    const auto i = static_cast<std::size_t>(property);
    return load_value(e.properties[i].type, record + (*offsets)[i], native);
  };
  const std::uint64_t whole = std::min<std::uint64_t>(left, bytes.size() / size);
  std::uint64_t k = 0;
  for (; k < whole; ++k) {
    const char* record = bytes.data() + k * size;
    const Point3 p{value(record, at.xyz[0]), value(record, at.xyz[1]), value(record, at.xyz[2])};
    if (!(std::fabs(p.x) <= Bvh::kMaxCoordinate && std::fabs(p.y) <= Bvh::kMaxCoordinate &&
          std::fabs(p.z) <= Bvh::kMaxCoordinate)) {
      break;
    }
    if (!pass_.store) continue;
    keep_position(p);
    if (keep_normals_) {
      mesh_.normals.push_back(
          {value(record, at.normal[0]), value(record, at.normal[1]), value(record, at.normal[2])});
    }
    if (keep_colors) {
      Color c;
      for (int j = 0; j < 3; ++j) {
        c[j] = color_channel(e.properties[static_cast<std::size_t>(at.color[j])].type,
                             value(record, at.color[j]));
      }
      mesh_.colors.push_back(c);
    }
  }
  in_.skip(static_cast<std::size_t>(k) * size);
  vertices_ += k;
  return k;
}

// The leading face records of a face element whose one property is its list of indices,
// decoded while each is a triangle of indices in range; how many.
std::uint64_t PlyMesh::fast_triangles(const Element& e, std::uint64_t left) {
  const Property& p = e.properties[0];
  const bool integer_items = p.type != PlyType::Float32 && p.type != PlyType::Float64;
  const std::string_view bytes = in_.binary_rest();
  if (!p.is_list || !integer_items || bytes.empty()) return 0;
  const std::size_t count_size = type_size(p.count_type), item_size = type_size(p.type);
  const std::size_t size = count_size + 3 * item_size;
  const bool native = in_.native_order();
  // Before the vertex element, indices are checked against its count at the end.
  const double limit = vertices_read_ ? static_cast<double>(vertices_) : 4294967295.0;
  const std::uint64_t whole = std::min<std::uint64_t>(left, bytes.size() / size);
  const std::uint64_t most = std::min<std::uint64_t>(kMaxTriangles, pass_.triangle_budget);
  std::uint64_t k = 0;
  for (; k < whole && triangles_ < most && may_store(1); ++k) {
    const char* record = bytes.data() + k * size;
    if (load_value(p.count_type, record, native) != 3.0) break;
    MeshTriangle t;
    bool in_range = true;
    for (std::size_t c = 0; c < 3; ++c) {
      const double v = load_value(p.type, record + count_size + c * item_size, native);
      in_range = in_range && v >= 0 && v < limit;
      t.v[c] = in_range ? static_cast<std::uint32_t>(v) : 0;
    }
    if (!in_range) break;
    for (const std::uint32_t v : t.v) note_early_corner(v);
    ++triangles_;
    if (pass_.store) add_triangle(t);
  }
  in_.skip(static_cast<std::size_t>(k) * size);
  return k;
}

// Whether the pass may store `n` triangles more: a storing pass that gives up at a budget
// (PlyPass::triangle_budget) stores no more than it. Its room for them is made once
// (triangle_room), so it never grows: growing holds the old room and the new while the
// triangles move, which would bound the copy, not the triangles, at the budget.
bool PlyMesh::may_store(std::uint64_t n) const { return triangles_ + n <= pass_.triangle_budget; }

// The room a storing pass makes for the records of `e`: as many as its data can hold
// (record_bound). A pipe's data has no size to tell, so a pass that gives up at a budget makes
// room for the count, which fits the budget (unvalidated_pass): room made at once is never
// moved, and what the records leave of it is never touched.
std::size_t PlyMesh::room_for(const Element& e) const {
  if (pass_.triangle_budget != UINT64_MAX && !data_bytes_) {
    return static_cast<std::size_t>(e.count);
  }
  return record_bound(e, ascii_, data_bytes_);
}

// The room a storing pass makes for the triangles of the faces `e`. One that gives up at a
// budget makes room for as many as it may store, or as the data can make if fewer (a corner
// takes at least two bytes in ASCII, one in binary, and a polygon of n corners makes n - 2
// triangles): made once, never moved, what the faces leave of it never touched, so that
// polygons that make more triangles than the count, within the budget, are read once.
std::size_t PlyMesh::triangle_room(const Element& e) const {
  if (pass_.triangle_budget == UINT64_MAX) return record_bound(e, ascii_, data_bytes_);
  std::uint64_t room = std::min<std::uint64_t>(pass_.triangle_budget, kMaxTriangles);
  if (data_bytes_) room = std::min(room, ascii_ ? *data_bytes_ / 2 : *data_bytes_);
  return static_cast<std::size_t>(room);
}

// One polygon, 0-based indices already checked against the vertices read so far, as a fan
// of triangles from its first corner.
std::optional<ParseError> PlyMesh::polygon(const std::vector<std::uint32_t>& corners) {
  if (corners.size() < 3) {
    return in_.error("a face needs at least 3 vertices, got " + std::to_string(corners.size()));
  }
  if (triangles_ + (corners.size() - 2) > kMaxTriangles) {
    return in_.error(too_many_triangles_message("in one mesh"));
  }
  if (!may_store(corners.size() - 2)) {
    gave_up_ = true;
    return in_.error("more than the triangles a pass stores unvalidated");
  }
  triangles_ += corners.size() - 2;
  for (const std::uint32_t v : corners) note_early_corner(v);
  if (!pass_.store) return std::nullopt;
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    MeshTriangle t;
    t.v = {corners[0], corners[i], corners[i + 1]};
    add_triangle(t);
  }
  return std::nullopt;
}

std::optional<ParseError> PlyMesh::faces(const Element& e) {
  int indices = find_property(e, "vertex_indices", true);
  if (indices < 0) indices = find_property(e, "vertex_index", true);
  if (indices < 0) {
    return ParseError{{file_, e.line, 1}, "the face element has no list 'vertex_indices'"};
  }
  if (pass_.store && pass_.sink && !vertices_read_) {
    early_room_ = triangle_room(e);
    early_.reserve(early_room_);
  } else if (pass_.store && !pass_.positions_only) {
    mesh_.triangles.reserve(triangle_room(e));
  }
  std::vector<std::uint32_t> corners;
  const bool one_list = e.properties.size() == 1;
  for (std::uint64_t k = 0; k < e.count; ++k) {
    if (one_list) {
      k += fast_triangles(e, e.count - k);
      if (k == e.count) break;
    }
    if (auto err = face(e, indices, corners)) return err;
  }
  // Room made for as many as a pass may store goes back to what the faces made, so that the
  // mesh counts (Mesh::memory_bytes, a scene's store budget) what it holds, not what it might.
  if (pass_.triangle_budget != UINT64_MAX &&
      mesh_.triangles.capacity() > mesh_.triangles.size()) {
    mesh_.triangles.shrink_to_fit();
  }
  if (pass_.triangle_budget != UINT64_MAX) early_room_ = early_.size();
  return std::nullopt;
}

// One face record, value by value; `indices` is its list of vertex indices.
std::optional<ParseError> PlyMesh::face(const Element& e, int indices,
                                        std::vector<std::uint32_t>& corners) {
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    double v = 0;
    if (!p.is_list) {
      if (auto err = in_.value(p.type, v)) return err;
      continue;
    }
    std::uint64_t n = 0;
    if (auto err = list_count(p, n)) return err;
    // A polygon of n corners is n - 2 triangles: one over the cap is refused before its
    // corners are held.
    if (static_cast<int>(i) == indices && n > 2 && triangles_ + (n - 2) > kMaxTriangles)
      return in_.error(too_many_triangles_message("in one mesh"));
    // A pass that may give up gives up before it holds the corners of a polygon past its
    // budget: only the validating pass, which stores no vertices, reads such a list.
    if (static_cast<int>(i) == indices && n > 2 && !may_store(n - 2)) {
      gave_up_ = true;
      return in_.error("more than the triangles a pass stores unvalidated");
    }
    if (static_cast<int>(i) == indices) corners.clear();
    for (; n > 0; --n) {
      if (auto err = in_.value(p.type, v)) return err;
      if (static_cast<int>(i) != indices) continue;
      // Before the vertex element, indices are checked against its count at the end.
      const double limit = vertices_read_ ? static_cast<double>(vertices_) : 4294967295.0;
      if (!(v >= 0 && v < limit) || v != std::floor(v)) {
        return in_.error("vertex index " + number_text(v) + " is out of range (" +
                         std::to_string(vertices_) + " vertices)");
      }
      corners.push_back(static_cast<std::uint32_t>(v));
    }
    if (static_cast<int>(i) == indices) {
      if (auto err = polygon(corners)) return err;
    }
  }
  return std::nullopt;
}

std::optional<ParseError> PlyMesh::skip(const Element& e) {
  // Records of no property take no bytes: however many, there is nothing to read.
  if (e.properties.empty()) return std::nullopt;
  double ignored = 0;
  for (std::uint64_t k = 0; k < e.count; ++k) {
    for (const Property& p : e.properties) {
      std::uint64_t n = 1;
      if (p.is_list) {
        if (auto err = list_count(p, n)) return err;
      }
      for (; n > 0; --n) {
        if (auto err = in_.value(p.type, ignored)) return err;
      }
    }
  }
  return std::nullopt;
}

// The indices of faces read before the vertices, checked now; and each corner's normal.
std::optional<ParseError> PlyMesh::finish(const Element& faces) {
  const std::uint64_t count = vertices_;
  if (first_bad_) {
    return ParseError{{file_, faces.line, 1},
                      "a face names vertex " + std::to_string(*first_bad_) + ", out of range (" +
                          std::to_string(count) + " vertices)"};
  }
  for (MeshTriangle& t : mesh_.triangles) {
    for (const std::uint32_t v : t.v) {
      if (v >= count) {
        return ParseError{{file_, faces.line, 1},
                          "a face names vertex " + std::to_string(v) + ", out of range (" +
                              std::to_string(count) + " vertices)"};
      }
    }
    if (has_normals_) t.n = t.v;
  }
  for (const std::array<std::uint32_t, 3>& v : early_) {
    for (const std::uint32_t c : v) {
      if (c >= count) {
        return ParseError{{file_, faces.line, 1},
                          "a face names vertex " + std::to_string(c) + ", out of range (" +
                              std::to_string(count) + " vertices)"};
      }
    }
  }
  sink_early_triangles();
  return std::nullopt;
}

// The triangles of faces read before the vertices, checked, to the sink in file order, as
// they would have come had the vertices been first; their mesh gets the room the faces' would
// have made (reserved, untouched where the sink folds them).
void PlyMesh::sink_early_triangles() {
  if (early_.empty()) return;
  if (!pass_.positions_only) mesh_.triangles.reserve(early_room_);
  for (const std::array<std::uint32_t, 3>& v : early_) {
    MeshTriangle t;
    t.v = v;
    if (has_normals_) t.n = t.v;
    (*pass_.sink)(mesh_, t);
  }
  std::vector<std::array<std::uint32_t, 3>>().swap(early_);
}

// The header's counts against the caps, before any data is read: each face is one triangle
// at least. And for a file of known size, the data of the leading elements of fixed-size
// records (scalars only; the vertices, in most files) against the bytes there are: a short
// file is refused before room is made for it, at the byte where reading would have stopped.
std::optional<ParseError> check_header(const Header& h, std::size_t start,
                                       std::optional<std::uint64_t> size, const std::string& file) {
  // The elements read into the mesh are the first of each name; the caps, in header order.
  bool vertices = false, faces = false;
  for (const Element& e : h.elements) {
    if (e.name == "vertex" && !std::exchange(vertices, true) && e.count > kMaxVertices) {
      return ParseError{{file, e.line, e.count_column}, too_many_vertices_message("in one mesh")};
    }
    if (e.name == "face" && !std::exchange(faces, true) && e.count > kMaxTriangles) {
      return ParseError{{file, e.line, e.count_column}, too_many_triangles_message("in one mesh")};
    }
  }
  if (!size || h.format == PlyFormat::Ascii) return std::nullopt;
  std::uint64_t at = start;
  for (const Element& e : h.elements) {
    std::size_t record = 0;
    const auto offsets = scalar_offsets(e, record);
    if (!offsets) break;
    if (record == 0 || e.count <= (*size - std::min(at, *size)) / record) {
      at += e.count * record;
      continue;
    }
    // The first value of the first record that does not fit.
    std::uint64_t value = at + (*size - at) / record * record;
    for (std::size_t i = 0; i < offsets->size(); ++i) {
      if (value + (*offsets)[i] + type_size(e.properties[i].type) > *size) {
        value += (*offsets)[i];
        break;
      }
    }
    return ParseError{{file, 1, 1},
                      "at byte " + std::to_string(value) + ": the file ends inside the data"};
  }
  return std::nullopt;
}

// The data after the header, element by element, into the mesh.
std::variant<MeshData, ParseError> read_body(const Header& h, DataReader& data,
                                             std::optional<std::uint64_t> data_bytes,
                                             const std::string& file_name, const PlyPass& pass,
                                             bool* gave_up = nullptr) {
  PlyMesh mesh(data, file_name, h.format == PlyFormat::Ascii, data_bytes, pass);
  const Element* vertices = nullptr;
  const Element* faces = nullptr;
  for (const Element& e : h.elements) {
    std::optional<ParseError> err;
    if (e.name == "vertex" && !vertices) {
      vertices = &e;
      err = mesh.vertices(e);
    } else if (e.name == "face" && !faces) {
      faces = &e;
      err = mesh.faces(e);
    } else {
      err = mesh.skip(e);
    }
    if (gave_up) *gave_up = mesh.gave_up();
    if (err) return *err;
  }
  if (!vertices) return ParseError{{file_name, 1, 1}, "no 'vertex' element in the header"};
  if (!faces) {
    return ParseError{{file_name, vertices->line, 1},
                      "no 'face' element: rayterm draws surfaces, not point clouds"};
  }
  if (auto err = mesh.finish(*faces)) return *err;
  return mesh.take();
}

// What a PLY's mesh takes stored, by its header: a position, a normal and a colour for each
// vertex at most, and a triangle for each face at least (a face of more corners makes more:
// a storing pass not validated gives up past its budget, PlyPass::triangle_budget).
std::uint64_t vertex_count(const Header& h) {
  for (const Element& e : h.elements) {
    if (e.name == "vertex") return e.count;
  }
  return 0;
}

// What one vertex stores: its position, and a normal and a colour when the vertex element
// has their three properties (as PlyMesh::vertices finds them).
std::uint64_t vertex_bytes(const Header& h) {
  std::uint64_t bytes = sizeof(Point3);
  for (const Element& e : h.elements) {
    if (e.name != "vertex") continue;
    const auto has = [&e](const std::string_view (&names)[3]) {
      return find_property(e, names[0], false) >= 0 && find_property(e, names[1], false) >= 0 &&
             find_property(e, names[2], false) >= 0;
    };
    constexpr std::string_view kNormal[] = {"nx", "ny", "nz"};
    if (has(kNormal)) bytes += sizeof(Vec3);
    for (const auto& names : kColorNames) {
      if (!has(names)) continue;
      bytes += sizeof(Color);
      break;
    }
    break;
  }
  return bytes;
}

// The storing pass a file may make before it is validated, when its header's counts fit the
// budget; nullopt when they do not (it is validated first).
std::optional<PlyPass> unvalidated_pass(const Header& h, std::uint64_t budget) {
  const std::uint64_t kVertexBytes = vertex_bytes(h);
  const std::uint64_t vertices = vertex_count(h);
  if (vertices > budget / kVertexBytes) return std::nullopt;
  const std::uint64_t triangles = (budget - vertices * kVertexBytes) / sizeof(MeshTriangle);
  for (const Element& e : h.elements) {
    if (e.name == "face") {
      if (e.count > triangles) return std::nullopt;
      break;
    }
  }
  return PlyPass{true, triangles, vertices};
}

// What a PLY's mesh takes at least once stored as a Mesh, by its header: a position, and a
// normal and a colour when it has them (vertex_bytes), for each vertex, and a triangle for
// each face (Mesh::predicted_bytes_at_least; a face of more corners makes more). Never more
// than Mesh::predicted_bytes of the mesh a plain load stores, so that a mesh asked to stand
// in by it (stand_in_pass) is one that the plain load would let stand in too.
std::uint64_t least_stored_bytes(const Header& h) {
  std::uint64_t faces = 0;
  for (const Element& e : h.elements) {
    if (e.name == "face") {
      faces = e.count;
      break;
    }
  }
  // Both counts are under their caps (check_header): the sum cannot wrap.
  return std::uint64_t{vertex_count(h)} * vertex_bytes(h) + Mesh::predicted_bytes_at_least(faces);
}

// A storing pass with a triangle sink, before it reads any data: when its mesh stands in
// (SourceStream::stands_in), the pass keeps the positions alone, in the stream's
// HeldPositions when it has one, and its sink folds every triangle from the first.
PlyPass stand_in_pass(const SourceStream& in, const Header& h, PlyPass pass) {
  if (pass.store && pass.sink && in.may_stand_in() && in.stands_in(least_stored_bytes(h))) {
    pass.positions_only = true;
    pass.held = in.held_positions();
    pass.distinct = in.distinct_positions();
  }
  return pass;
}

// The positions a storing pass that gave up held for its stand-in, let go before the pass
// that validates: the next storing pass holds them again from the first.
void let_go_held(const PlyPass& pass, const bool* gave_up) {
  if (pass.held && gave_up && *gave_up) *pass.held = HeldPositions();
}

// How a pass over a file goes: stored when its counts fit the budget (giving up past it),
// or validated, or stored after it was validated.
enum class PlyMode { Auto, Validate, Store };

PlyPass pass_for(PlyMode mode, const Header& h) {
  return PlyPass{mode != PlyMode::Validate, UINT64_MAX, vertex_count(h)};
}

// ASCII data from a file (the header is in `read`, the data from `start` on, at line `line`),
// a block of lines at a time under the text caps: never held whole. Text after the data is
// not read, as after binary data.
std::variant<MeshData, ParseError> stream_text(SourceStream& in, std::string& read,
                                               std::size_t start, int line, const Header& h,
                                               std::optional<std::uint64_t> data_bytes,
                                               const std::string& file_name, const PlyPass& pass,
                                               bool* gave_up) {
  if (!in.count_lines(read)) return *in.error();
  read.erase(0, start);
  LineBlocks blocks(in, std::move(read), line);
  BlockWords text(blocks, line);
  DataReader data(text, file_name);
  auto mesh = read_body(h, data, data_bytes, file_name, pass, gave_up);
  if (blocks.error()) return *blocks.error();
  return mesh;
}

// The bytes check_header checks against a file's size: those of the leading elements of
// fixed-size records, up to the first with a list (UINT64_MAX when that does not fit).
std::uint64_t fixed_data_bytes(const Header& h) {
  std::uint64_t total = 0;
  for (const Element& e : h.elements) {
    std::size_t record = 0;
    if (!scalar_offsets(e, record)) break;
    if (record != 0 && e.count > (UINT64_MAX - total) / record) return UINT64_MAX;
    total += e.count * record;
  }
  return total;
}

// A pipe's or a device's leading elements of fixed-size records whose data, with the `start`
// bytes of header before it, passes `max_bytes` (the stream's cap): refused at the count of the
// element that passes it, before any data is held (a file of known size is checked against
// that size instead, by check_header).
std::optional<ParseError> check_data_cap(const Header& h, std::size_t start,
                                         std::uint64_t max_bytes, const std::string& file) {
  std::uint64_t total = start;
  for (const Element& e : h.elements) {
    std::size_t record = 0;
    if (!scalar_offsets(e, record)) break;
    const std::uint64_t room = max_bytes - std::min(total, max_bytes);
    if (record != 0 && e.count > room / record) {
      return ParseError{{file, e.line, e.count_column},
                        "the data of " + std::to_string(e.count) + " " + quoted_word(e.name) +
                            " records would pass " + byte_size_text(max_bytes) +
                            ", the largest file rayterm reads"};
    }
    total += e.count * record;
  }
  return std::nullopt;
}

// A regular file to be validated before it is stored, told after its header (a pipe or a
// device is validated as it is read, tee_data). `validate_first` tells the caller to read it again,
// validating; the error returned then is a placeholder.
ParseError read_again(SourceStream& in, bool& validate_first) {
  validate_first = true;
  return ParseError{{in.path(), 1, 1}, "read again, validating first"};
}

// One pass over the data of a PLY file whose header is read, as `pass` says: ASCII a block
// of lines at a time, binary a chunk at a time (bytes after the data are not read: parse_ply
// ignores them too).
std::variant<MeshData, ParseError> data_pass(SourceStream& in, std::string read, const Header& h,
                                             std::size_t start, int line,
                                             std::optional<std::uint64_t> data_bytes,
                                             const std::string& file_name, const PlyPass& pass,
                                             bool* gave_up) {
  PlyPass sunk = pass;
  if (pass.store) {
    in.storing();
    sunk.sink = in.triangle_sink();
    sunk = stand_in_pass(in, h, sunk);
  }
  if (h.format == PlyFormat::Ascii) {
    auto mesh = stream_text(in, read, start, line, h, data_bytes, file_name, sunk, gave_up);
    let_go_held(sunk, gave_up);
    return mesh;
  }
  DataReader data(in, std::move(read), start, h.format, file_name);
  auto mesh = read_body(h, data, data_bytes, file_name, sunk, gave_up);
  let_go_held(sunk, gave_up);
  if (in.error()) return *in.error();
  return mesh;
}

// The data of a pipe or a device whose counts pass the store budget: validated as it is read
// (SourceStream::tee keeps the bytes the pass reads, and no more), so that an error is
// reported at once with nothing stored, then stored from the bytes kept and the rest of the
// pipe. It cannot be read from its first byte again, so both passes start after the header.
std::variant<MeshData, ParseError> tee_data(SourceStream& in, const std::string& read,
                                            const Header& h, std::size_t start, int line,
                                            std::optional<std::uint64_t> data_bytes,
                                            const std::string& file_name) {
  // The lines read so far are counted before the tee begins, so that its rewind comes back
  // to them counted.
  if (h.format == PlyFormat::Ascii && !in.count_lines(read)) return *in.error();
  if (!in.tee()) return *in.error();
  auto checked = data_pass(in, read, h, start, line, data_bytes, file_name,
                           pass_for(PlyMode::Validate, h), nullptr);
  if (std::holds_alternative<ParseError>(checked)) {
    in.end_tee();
    return checked;
  }
  if (!in.rewind()) {
    return in.error() ? *in.error()
                      : ParseError{{file_name, 1, 1}, "cannot read " + in.what() + " twice"};
  }
  return data_pass(in, read, h, start, line, data_bytes, file_name, pass_for(PlyMode::Store, h),
                   nullptr);
}

// The data of a pipe or a device whose counts fit the store budget: stored as it comes while
// every byte the pass reads is kept (SourceStream::tee), so that a storing pass that gives up
// at the budget (faces of more corners than three make more triangles than the header
// counts) comes back to the start of the data, as a file's comes back to its first byte: the
// data is then validated from the bytes kept, and stored (tee_data). A pipe cannot be read
// again, and its header cannot tell: any face list may make many triangles of one face. So
// every such pipe is teed, rather than validated first when its counts could pass the budget
// once polygons are cut, which would be every pipe with a face list: a pipe that does not
// give up is read and parsed once, at the price of its bytes kept while it is stored (at
// most kStoringHoldMemoryBytes in memory, the rest in the temporary file), let go when it
// ends; one whose bytes cannot be kept (no room for the temporary file) is stored all the
// same, and refused with the reason only if it gives up.
std::variant<MeshData, ParseError> store_teed(SourceStream& in, const std::string& read,
                                              const Header& h, std::size_t start, int line,
                                              std::optional<std::uint64_t> data_bytes,
                                              const std::string& file_name, const PlyPass& pass) {
  if (h.format == PlyFormat::Ascii && !in.count_lines(read)) return *in.error();
  if (!in.tee(SourceStream::Tee::Storing)) return *in.error();
  bool gave_up = false;
  auto mesh = data_pass(in, read, h, start, line, data_bytes, file_name, pass, &gave_up);
  if (!gave_up) {
    in.end_tee();
    return mesh;
  }
  if (!in.rewind()) {
    return in.error() ? *in.error()
                      : ParseError{{file_name, 1, 1}, "cannot read " + in.what() + " twice"};
  }
  return tee_data(in, read, h, start, line, data_bytes, file_name);
}

// The data of a PLY file whose header is read (`read` holds the bytes so far, after a
// byte-order mark of `mark` bytes; the data starts at `start`). Binary data from a pipe or a
// device is held first, as far as check_header checks a file's size and one byte more: one
// that ends there is refused before room is made, as a regular file is. In PlyMode::Auto, a
// regular file whose counts pass the store budget, or whose storing pass gives up, sets
// `validate_first`: the caller reads it again (read_again), validating first. A pipe or a
// device whose counts pass it is validated as it is read (tee_data); one whose counts fit it
// is stored teed, to be validated from the bytes kept if it gives up (store_teed).
std::variant<MeshData, ParseError> stream_body(SourceStream& in, std::string& read, const Header& h,
                                               std::size_t start, int line, std::size_t mark,
                                               const std::string& file_name, PlyMode mode,
                                               bool& validate_first) {
  std::optional<PlyPass> pass = pass_for(mode, h);
  if (mode == PlyMode::Auto) pass = unvalidated_pass(h, in.store_budget());
  const bool pipe = !in.size();
  if (pipe) {
    if (auto err = check_header(h, start, std::nullopt, file_name)) return *err;
  }
  if (pipe && h.format != PlyFormat::Ascii) {
    if (auto err = check_data_cap(h, start, in.max_bytes(), file_name)) return *err;
    const std::uint64_t data_read = read.size() - std::min(read.size(), start);
    const std::uint64_t most = fixed_data_bytes(h);
    if (!in.hold(most - std::min(most, data_read))) return *in.error();
  }
  std::optional<std::uint64_t> data_bytes;
  if (in.size()) data_bytes = *in.size() - std::min<std::uint64_t>(*in.size(), mark + start);
  const std::optional<std::uint64_t> size =
      data_bytes ? std::optional<std::uint64_t>(start + *data_bytes) : std::nullopt;
  if (auto err = check_header(h, start, size, file_name)) return *err;
  if (!pass && pipe) return tee_data(in, read, h, start, line, data_bytes, file_name);
  if (!pass) return read_again(in, validate_first);
  if (pipe) return store_teed(in, read, h, start, line, data_bytes, file_name, *pass);
  bool gave_up = false;
  auto mesh =
      data_pass(in, std::move(read), h, start, line, data_bytes, file_name, *pass, &gave_up);
  if (gave_up) validate_first = true;
  return mesh;
}

// The body of a PLY in memory (the data from `start` on, at line `line`), in one pass.
std::variant<MeshData, ParseError> body_in_memory(std::string_view bytes, std::size_t start,
                                                  int line, const Header& h,
                                                  const std::string& file_name, const PlyPass& pass,
                                                  bool* gave_up) {
  if (h.format == PlyFormat::Ascii) {
    LineBlocks blocks(bytes.substr(start), line);
    BlockWords text(blocks, line);
    DataReader data(text, file_name);
    return read_body(h, data, bytes.size() - start, file_name, pass, gave_up);
  }
  DataReader data(bytes, start, h.format, file_name);
  return read_body(h, data, bytes.size() - start, file_name, pass, gave_up);
}

// parse_ply with a store budget (kStoreBudgetBytes): a mesh that would store more is
// validated first, as from a stream. `in`, when given, is told when the storing begins.
std::variant<MeshData, ParseError> parse_ply_budget(std::string_view bytes,
                                                    const std::string& file_name,
                                                    std::uint64_t budget, const SourceStream* in) {
  // The header is text: a UTF-8 byte-order mark is skipped (offsets count from after it), a
  // UTF-16 or UTF-32 one is refused.
  auto text = skip_byte_order_mark(bytes, file_name);
  if (auto* e = std::get_if<ParseError>(&text)) return std::move(*e);
  bytes = std::get<std::string_view>(text);
  WordReader words(bytes);
  auto header = HeaderReader(words, file_name).run();
  if (auto* e = std::get_if<ParseError>(&header)) return std::move(*e);
  const Header& h = std::get<Header>(header);
  const std::size_t start = words.offset();
  if (auto err = check_header(h, start, bytes.size(), file_name)) return *err;
  const std::optional<PlyPass> unvalidated = unvalidated_pass(h, budget);
  bool gave_up = !unvalidated;
  // A storing pass's triangles go to the stream's sink, when it has one.
  const auto storing = [in, &h](PlyPass pass) {
    if (in) {
      in->storing();
      pass.sink = in->triangle_sink();
      pass = stand_in_pass(*in, h, pass);
    }
    return pass;
  };
  if (unvalidated) {
    const PlyPass pass = storing(*unvalidated);
    auto mesh = body_in_memory(bytes, start, words.line(), h, file_name, pass, &gave_up);
    if (!gave_up) return mesh;
    let_go_held(pass, &gave_up);
  }
  auto checked = body_in_memory(bytes, start, words.line(), h, file_name,
                                pass_for(PlyMode::Validate, h), nullptr);
  if (std::holds_alternative<ParseError>(checked)) return checked;
  return body_in_memory(bytes, start, words.line(), h, file_name,
                        storing(pass_for(PlyMode::Store, h)), nullptr);
}

}  // namespace

namespace {

// A file read whole before its header was parsed (it is shorter than a chunk): parsed as
// parse_ply does, with the text caps applied first when its header says ASCII.
std::variant<MeshData, ParseError> parse_whole(SourceStream& in, const std::string& read,
                                               const std::string& file_name) {
  auto text = skip_byte_order_mark(read, file_name);
  if (const auto* unmarked = std::get_if<std::string_view>(&text)) {
    WordReader words(*unmarked);
    auto header = HeaderReader(words, file_name).run();
    const auto* h = std::get_if<Header>(&header);
    if (h && h->format == PlyFormat::Ascii && !in.count_lines(read)) return *in.error();
  }
  return parse_ply_budget(read, file_name, in.store_budget(), &in);
}

}  // namespace

std::variant<MeshData, ParseError> parse_ply(std::string_view bytes, const std::string& file_name) {
  return parse_ply_budget(bytes, file_name, kStoreBudgetBytes, nullptr);
}

namespace {

// One pass over a PLY file being read, as `mode` says (stream_body).
std::variant<MeshData, ParseError> load_ply_pass(SourceStream& in, const std::string& file_name,
                                                 PlyMode mode, bool& validate_first) {
  // The header a chunk at a time, parsed once its whole lines hold it; a file that ends first
  // is all in memory, and read as parse_ply reads it.
  std::string read;
  std::size_t mark = 0;  // the byte-order mark's length, once known
  bool marked = false;
  // The file's bytes from its first, for parse_ply, which checks the mark itself: a UTF-8 mark
  // taken off `read` goes back in front (else a second mark after it would be taken as one).
  const auto whole = [&] { return (mark > 0 ? std::string("\xEF\xBB\xBF") : "") + read; };
  for (;;) {
    const std::size_t got = in.read(read, in.chunk_bytes());
    if (in.error()) return *in.error();
    if (got < in.chunk_bytes()) return parse_whole(in, whole(), file_name);
    if (!marked && read.size() >= 4) {
      auto text = skip_byte_order_mark(read, file_name);
      if (auto* e = std::get_if<ParseError>(&text)) return std::move(*e);
      mark = read.size() - std::get<std::string_view>(text).size();
      read.erase(0, mark);
      marked = true;
    }
    if (!marked) continue;
    // A first line that is not `ply` is refused at once (a device of zeros has no newline).
    const std::size_t magic = read.find_first_not_of(" \t\r\v\f");
    if (magic != std::string::npos && read.size() >= magic + 4 &&
        (read.compare(magic, 3, "ply") != 0 ||
         std::string_view(" \t\r\v\f\n").find(read[magic + 3]) == std::string_view::npos)) {
      return rt::parse_ply(whole(), file_name);
    }
    const std::size_t cut = read.rfind('\n');
    if (cut != std::string::npos) {
      WordReader words(std::string_view(read).substr(0, cut + 1));
      HeaderReader reader(words, file_name);
      auto header = reader.run();
      if (auto* h = std::get_if<Header>(&header))
        return stream_body(in, read, *h, words.offset(), words.line(), mark, file_name, mode,
                           validate_first);
      if (!reader.ran_out()) return std::get<ParseError>(std::move(header));
    }
    if (read.size() > kMaxHeaderBytes) return header_too_long(file_name);
  }
}

}  // namespace

std::variant<MeshData, ParseError> load_ply(SourceStream& in, const std::string& file_name) {
  bool validate_first = false;
  auto mesh = load_ply_pass(in, file_name, PlyMode::Auto, validate_first);
  if (!validate_first) return mesh;
  // Validated from the first byte, storing nothing, then read again and stored.
  const auto cannot_reread = [&in] {
    return in.error() ? *in.error()
                      : ParseError{{in.path(), 1, 1}, "cannot read " + in.what() + " twice"};
  };
  if (!in.rewind()) return cannot_reread();
  auto checked = load_ply_pass(in, file_name, PlyMode::Validate, validate_first);
  if (std::holds_alternative<ParseError>(checked)) return checked;
  if (!in.rewind()) return cannot_reread();
  return load_ply_pass(in, file_name, PlyMode::Store, validate_first);
}

}  // namespace rt
