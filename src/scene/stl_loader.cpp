// The STL reader: the size decides binary or ASCII, then one loop per form.
#include "scene/stl_loader.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "geometry/bvh.h"
#include "scene/block_words.h"
#include "scene/byte_reader.h"
#include "scene/limits.h"
#include "scene/line_blocks.h"
#include "scene/source_file.h"
#include "scene/tokenizer.h"
#include "scene/quote.h"

namespace rt {

namespace {

constexpr std::size_t kHeaderBytes = 80, kCountBytes = 4, kRecordBytes = 50;

std::uint32_t triangle_count(std::string_view bytes) {
  std::uint32_t n = 0;
  ByteReader(bytes, kHeaderBytes).read(ByteOrder::Little, n);
  return n;
}

bool same_word(std::string_view word, std::string_view lower_keyword) {
  if (word.size() != lower_keyword.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    const char c = word[i] >= 'A' && word[i] <= 'Z' ? static_cast<char>(word[i] + 32) : word[i];
    if (c != lower_keyword[i]) return false;
  }
  return true;
}

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() &&
         (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) {
    ++i;
  }
  return bytes.size() >= i + 5 && same_word(bytes.substr(i, 5), "solid");
}

// ---- Binary ----------------------------------------------------------------------------

ParseError binary_error(const std::string& file, std::size_t offset, const std::string& what) {
  return {{file, 1, 1}, "at byte " + std::to_string(offset) + ": " + what};
}

std::string size_message(std::uint64_t n, std::uint64_t expected, const std::string& has) {
  return "the header counts " + std::to_string(n) + " triangles, which take " +
         std::to_string(expected) + " bytes, but the file has " + has;
}

// The first coordinate that is not finite or beyond ±1e30: its byte and its triangle.
struct BadCoordinate {
  std::uint64_t offset = 0;
  std::uint64_t triangle = 0;
};

ParseError bad_coordinate_error(const std::string& file, const BadCoordinate& bad) {
  return binary_error(file, bad.offset,
                      "triangle " + std::to_string(bad.triangle + 1) +
                          ": a coordinate is not finite or beyond ±1e30");
}

// Appends the whole 50-byte records of `records` to the mesh (each triangle to `sink` when
// given), the first of them triangle `first`; stops at the first bad coordinate and says where.
std::optional<BadCoordinate> decode_records(std::string_view records, std::uint64_t first,
                                            MeshData& mesh, const TriangleSink* sink = nullptr) {
  ByteReader in(records);
  const std::uint64_t count = records.size() / kRecordBytes;
  const std::uint64_t start = kHeaderBytes + kCountBytes + kRecordBytes * first;
  for (std::uint64_t k = 0; k < count; ++k) {
    in.skip(12);  // the facet normal
    MeshTriangle t;
    for (int corner = 0; corner < 3; ++corner) {
      float xyz[3];
      for (float& c : xyz) {
        const std::size_t at = in.offset();
        in.read(ByteOrder::Little, c);
        if (!std::isfinite(c) || std::fabs(c) > Bvh::kMaxCoordinate) {
          return BadCoordinate{start + at, first + k};
        }
      }
      t.v[corner] = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back({xyz[0], xyz[1], xyz[2]});
    }
    if (sink) {
      (*sink)(mesh, t);
    } else {
      mesh.triangles.push_back(t);
    }
    in.skip(2);  // the attribute byte count
  }
  return std::nullopt;
}

// The error of a binary STL of `size` bytes that begins with `head` (84 bytes, or all of a
// shorter file), when its size is not the one its count gives.
std::optional<ParseError> size_error(std::string_view head, std::uint64_t size,
                                     const std::string& file) {
  if (size < kHeaderBytes + kCountBytes) {
    return binary_error(file, static_cast<std::size_t>(size),
                        "the file ends inside the 84-byte header of a binary STL (it has " +
                            std::to_string(size) +
                            " bytes and does not begin with "
                            "'solid')");
  }
  const std::uint64_t n = triangle_count(head);
  const std::uint64_t expected = kHeaderBytes + kCountBytes + kRecordBytes * n;
  if (expected != size) {
    return binary_error(file, kHeaderBytes, size_message(n, expected, std::to_string(size)));
  }
  return std::nullopt;
}

std::variant<MeshData, ParseError> parse_binary(std::string_view bytes, const std::string& file) {
  if (auto e = size_error(bytes, bytes.size(), file)) return *e;
  const std::uint64_t n = triangle_count(bytes);
  if (n > kMaxTriangles) {
    return binary_error(file, kHeaderBytes, too_many_triangles_message("in one mesh"));
  }
  MeshData mesh;
  mesh.positions.reserve(3 * n);
  mesh.triangles.reserve(n);
  if (auto bad = decode_records(bytes.substr(kHeaderBytes + kCountBytes), 0, mesh)) {
    return bad_coordinate_error(file, *bad);
  }
  return mesh;
}

// What a triangle of a binary STL takes stored: three positions and the triangle.
constexpr std::uint64_t kStoredBytesPerTriangle = 3 * sizeof(Point3) + sizeof(MeshTriangle);

// The `n` records of a binary STL of `expected` bytes, after its header, a batch at a time:
// into `mesh`, or (a validating pass, `store` false) decoded and dropped batch by batch. An
// error when a coordinate is bad or the file is not `expected` bytes after all.
std::optional<ParseError> read_records(SourceStream& in, std::uint64_t n, std::uint64_t expected,
                                       const std::string& file, MeshData& mesh, bool store) {
  // Batches of at most 64 KiB, below the size malloc maps on its own: a buffer that is
  // mapped and freed would raise its threshold and leave the BVH's blocks on the heap, a
  // larger peak.
  constexpr std::size_t kBatchBytes = std::size_t{1} << 16;
  const std::uint64_t per_read =
      std::max<std::size_t>(std::min(in.chunk_bytes(), kBatchBytes) / kRecordBytes, 1);
  std::string records;
  for (std::uint64_t done = kHeaderBytes + kCountBytes; done < expected;) {
    const auto want = static_cast<std::size_t>(std::min(expected - done, per_read * kRecordBytes));
    records.clear();
    const std::size_t got = in.read(records, want);
    if (in.error()) return *in.error();
    const std::uint64_t first = (done - kHeaderBytes - kCountBytes) / kRecordBytes;
    const TriangleSink* sink = store ? in.triangle_sink() : nullptr;
    if (auto bad = decode_records(records, first, mesh, sink)) {
      return bad_coordinate_error(file, *bad);
    }
    if (!store) {
      mesh.positions.clear();
      mesh.triangles.clear();
    }
    done += got;
    if (got < want) {
      return binary_error(file, kHeaderBytes, size_message(n, expected, std::to_string(done)));
    }
  }
  records.clear();
  if (!in.at_end(records)) {
    if (in.error()) return *in.error();
    return binary_error(file, kHeaderBytes, size_message(n, expected, "more"));
  }
  return std::nullopt;
}

// A binary STL from a file, its 84-byte header read: the size and the count checked against
// the caps before the body is read, then the records a chunk at a time. A pipe or a device is
// held first (its count checked first), no further than the count allows plus one byte to
// find trailing data: then its size is checked as a regular file's.
std::variant<MeshData, ParseError> stream_binary(SourceStream& in, std::string_view head,
                                                 const std::string& file) {
  const std::uint64_t n = triangle_count(head);
  const std::uint64_t expected = kHeaderBytes + kCountBytes + kRecordBytes * n;
  if (!in.size()) {
    if (n > kMaxTriangles) {
      return binary_error(file, kHeaderBytes, too_many_triangles_message("in one mesh"));
    }
    if (!in.hold(expected - std::min(expected, in.bytes_read()))) return *in.error();
    if (!in.size()) return binary_error(file, kHeaderBytes, size_message(n, expected, "more"));
  }
  const std::uint64_t size = *in.size();
  if (size != expected) {
    return binary_error(file, kHeaderBytes, size_message(n, expected, std::to_string(size)));
  }
  if (n > kMaxTriangles) {
    return binary_error(file, kHeaderBytes, too_many_triangles_message("in one mesh"));
  }
  // A body that would store more than the budget is read once storing nothing (the same
  // decoding, so the same first error), then again from after its header.
  if (in.must_validate(n * kStoredBytesPerTriangle)) {
    MeshData scratch;
    if (auto e = read_records(in, n, expected, file, scratch, false)) return *e;
    if (!in.rewind()) {
      if (in.error()) return *in.error();
      return ParseError{{file, 1, 1}, "cannot read " + in.what() + " twice"};
    }
    // A regular file starts again at its first byte, a held pipe where it was held: after its
    // header, or at its first byte when the sniffing held it (its header handed back).
    std::string again;
    if (in.next_offset() == 0 &&
        in.read(again, kHeaderBytes + kCountBytes) != kHeaderBytes + kCountBytes) {
      return in.error() ? *in.error()
                        : ParseError{{file, 1, 1}, "the file changed while it was read"};
    }
  }
  in.storing();
  MeshData mesh;
  mesh.positions.reserve(3 * n);
  mesh.triangles.reserve(n);
  if (auto e = read_records(in, n, expected, file, mesh, true)) return *e;
  return mesh;
}

// ---- ASCII -----------------------------------------------------------------------------

class AsciiStl {
 public:
  // `store` false: a validating pass, which reads every facet and stores none (only the
  // part names, which the caps count), so that its errors are the storing pass's.
  // `budget`: the most a storing pass may hold before it gives up (gave_up()), to be read
  // again validated first.
  AsciiStl(BlockWords& in, const std::string& file, bool store = true,
           std::uint64_t budget = UINT64_MAX, const TriangleSink* sink = nullptr)
      : in_(in), file_(file), store_(store), budget_(budget), sink_(sink) {}
  std::variant<MeshData, ParseError> run();
  bool gave_up() const { return gave_up_; }

 private:
  ParseError error_at(const Word& w, const std::string& message) const {
    return {{file_, w.line, w.column}, message};
  }
  ParseError error_at_end(const std::string& message) const {
    return {{file_, in_.line(), in_.column()}, message};
  }
  std::optional<ParseError> expect(std::string_view keyword);
  std::optional<ParseError> number(double& out);
  std::optional<ParseError> facet(std::uint32_t part);
  bool over_budget() const;

  BlockWords& in_;
  const std::string& file_;
  bool store_ = true;
  std::uint64_t budget_ = UINT64_MAX;
  bool gave_up_ = false;
  std::size_t name_bytes_ = 0;  // of the part names, against kMaxNameBytes
  const TriangleSink* sink_ = nullptr;  // where the triangles go, when not into the mesh
  std::size_t triangles_ = 0;   // read so far, stored or not
  MeshData mesh_;
};

std::optional<ParseError> AsciiStl::expect(std::string_view keyword) {
  const std::optional<Word> w = in_.next();
  if (!w) return error_at_end("the file ends where " + quoted_word(keyword) + " should be");
  if (!same_word(w->text, keyword)) {
    return error_at(*w, "expected " + quoted_word(keyword) + ", got " + quoted_word(w->text));
  }
  return std::nullopt;
}

std::optional<ParseError> AsciiStl::number(double& out) {
  const std::optional<Word> w = in_.next();
  if (!w) return error_at_end("the file ends where a number should be");
  const ParsedNumber n = parse_number(w->text);
  if (n.status == NumberStatus::NotANumber) {
    return error_at(*w, "bad number " + quoted_word(w->text));
  }
  if (n.status == NumberStatus::NotFinite || std::fabs(n.value) > Bvh::kMaxCoordinate) {
    return error_at(*w, "number " + quoted_word(w->text) + " is not finite or beyond ±1e30");
  }
  out = n.value;
  return std::nullopt;
}

// Whether storing one facet more could hold more than the budget: the bytes of the vectors'
// elements, twice those of a vector that must grow for it, since growing copies the elements
// while the old room is held; and the part names, each in the list and in the map (their
// text twice, and about 128 bytes for the strings and the map's node).
bool AsciiStl::over_budget() const {
  if (!store_ || budget_ == UINT64_MAX) return false;
  const auto held = [](const auto& v, std::size_t more) {
    const std::uint64_t bytes = (v.size() + more) * sizeof(v[0]);
    return v.size() + more > v.capacity() ? bytes + v.size() * sizeof(v[0]) : bytes;
  };
  const std::uint64_t names = 2 * std::uint64_t{name_bytes_} + 128 * mesh_.part_names.size();
  return held(mesh_.positions, 3) + held(mesh_.triangles, 1) + names > budget_;
}

// The rest of a facet, after its `facet` keyword.
std::optional<ParseError> AsciiStl::facet(std::uint32_t part) {
  double ignored = 0;
  if (auto e = expect("normal")) return e;
  for (int i = 0; i < 3; ++i) {
    if (auto e = number(ignored)) return e;
  }
  if (auto e = expect("outer")) return e;
  if (auto e = expect("loop")) return e;
  MeshTriangle t;
  t.part = part;
  for (int corner = 0; corner < 3; ++corner) {
    if (auto e = expect("vertex")) return e;
    Point3 p;
    for (int i = 0; i < 3; ++i) {
      if (auto e = number(p[i])) return e;
    }
    t.v[corner] = static_cast<std::uint32_t>(mesh_.positions.size());
    if (store_) mesh_.positions.push_back(p);
  }
  if (auto e = expect("endloop")) return e;
  if (auto e = expect("endfacet")) return e;
  ++triangles_;
  if (store_ && sink_) {
    (*sink_)(mesh_, t);
  } else if (store_) {
    mesh_.triangles.push_back(t);
  }
  return std::nullopt;
}

std::variant<MeshData, ParseError> AsciiStl::run() {
  std::unordered_map<std::string, std::uint32_t> parts{{"", 0}};
  std::optional<Word> w = in_.next();
  while (w) {
    if (!same_word(w->text, "solid")) {
      return error_at(*w, "expected 'solid', got " + quoted_word(w->text));
    }
    const std::string name(in_.rest_of_line());
    if (!parts.contains(name) &&
        passes_name_caps(mesh_.part_names.size(), name_bytes_, name.size()))
      return error_at(*w, too_many_names_message());
    const auto [it, added] = parts.try_emplace(name, mesh_.part_names.size());
    if (added) {
      mesh_.part_names.push_back(name);
      name_bytes_ += name.size();
    }
    for (w = in_.next(); w && same_word(w->text, "facet"); w = in_.next()) {
      // The room grows as the facets come, capped as they come (no count is declared).
      if (triangles_ >= kMaxTriangles) {
        return error_at(*w, too_many_triangles_message("in one mesh"));
      }
      if (over_budget()) {
        gave_up_ = true;
        return error_at(*w, "more than a pass stores unvalidated");
      }
      if (auto e = facet(it->second)) return *e;
    }
    if (!w) break;  // no `endsolid`: forgiven at the end of the file
    if (!same_word(w->text, "endsolid")) {
      return error_at(*w, "expected 'facet' or 'endsolid', got " + quoted_word(w->text));
    }
    in_.rest_of_line();
    w = in_.next();
  }
  return std::move(mesh_);
}

// Whether a file whose first bytes (after a UTF-8 mark) are `text`, of `size` bytes after the
// mark (nullopt for a pipe not held), is ASCII STL by them, as parse_stl finds: a whole header
// that begins with "solid" and holds no NUL byte, whose count does not give the file's size
// (for a pipe not held: gives none under the file cap). A NUL byte further on still makes it
// binary.
bool ascii_header(std::string_view text, std::optional<std::uint64_t> size) {
  if (text.size() < kHeaderBytes + kCountBytes || text.find('\0') != std::string_view::npos ||
      !starts_with_solid(text)) {
    return false;
  }
  const std::uint64_t expected =
      kHeaderBytes + kCountBytes + kRecordBytes * std::uint64_t{triangle_count(text)};
  return size ? *size != expected : expected > kMaxFileBytes;
}

// An ASCII STL whose first bytes `head` (a UTF-8 mark of `mark` bytes, then the header) are
// read, the rest read a block of lines at a time under the text caps, never held whole. A NUL
// byte anywhere makes it the binary file of the wrong size that parse_stl finds, so after an
// error or a NUL the rest is still read (not parsed): a cap passed comes first, then the
// size, then the text's own error, as when the file is read whole. A storing pass given a
// `budget` that gives up there sets `gave_up` and returns at once: the stream is read again.
std::variant<MeshData, ParseError> stream_ascii(SourceStream& in, std::string head,
                                                std::size_t mark, const std::string& file,
                                                bool store = true,
                                                std::uint64_t budget = UINT64_MAX,
                                                bool* gave_up = nullptr) {
  if (!in.count_lines(head)) return *in.error();
  const std::string header = head.substr(mark, kHeaderBytes + kCountBytes);
  LineBlocks blocks(in, head.substr(mark), 1);
  BlockWords words(blocks, 1, BlockWords::Nul::Stops);
  if (store) in.storing();
  AsciiStl reader(words, file, store, budget, store ? in.triangle_sink() : nullptr);
  auto mesh = reader.run();
  if (reader.gave_up()) {
    if (gave_up) *gave_up = true;
    return mesh;
  }
  // A pass that failed is not read again: a teed pipe keeps no more of its bytes.
  if (std::holds_alternative<ParseError>(mesh) || words.saw_nul()) in.end_tee();
  words.drain();
  if (blocks.error()) return *blocks.error();
  if (words.saw_nul()) {
    // ascii_header made sure the size is not the one the count gives.
    // (A file that grew while read to the size the count gives is refused all the same.)
    std::optional<ParseError> e = size_error(header, in.bytes_read() - mark, file);
    if (e) return *e;
    return ParseError{{file, 1, 1}, "the file changed while it was read"};
  }
  return mesh;
}

// A facet of ASCII STL takes at least 86 bytes ("facet normal 0 0 0", "outer loop", three
// "vertex 0 0 0", "endloop endfacet", one blank or newline between words) and stores
// three positions and a triangle.
constexpr std::uint64_t kLeastFacetBytes = 86;

// After a pass over a teed pipe or a file: back to where it began, the head's bytes after that
// read again and compared. A regular file starts again at its first byte, a held pipe where it
// was held (after the header's count bytes, or at its first byte when the sniffing held it), a
// teed one after the head.
std::optional<ParseError> come_back(SourceStream& in, const std::string& head,
                                    const std::string& file) {
  const bool rewound = in.rewind();
  const std::size_t kept = std::min<std::uint64_t>(in.next_offset(), head.size());
  std::string again = head.substr(0, kept);
  if (rewound && in.read(again, head.size() - kept) == head.size() - kept && again == head) {
    return std::nullopt;
  }
  if (in.error()) return *in.error();
  return ParseError{{file, 1, 1}, "the file changed while it was read"};
}

// stream_ascii, validating first a regular file whose size lets it store more than the budget:
// read once storing nothing, then again from its first byte. A pipe or a device has no size
// to tell: it is stored as it is read, every byte kept (SourceStream::tee), by a pass that
// gives up before it holds more than the budget; then (or at once, under a budget too small
// for a facet, or for a pipe held as far as its count bytes give, `store_first` false) it is
// validated from the bytes kept and the rest of the pipe, which are kept too, then stored
// from them. The storing pass gives up at half the budget, the bytes kept in memory taking
// at most kStoringHoldMemoryBytes more: so a pipe of up to about 600,000 facets is read once,
// and one refused holds about the budget at most, as a file does. When the bytes cannot be
// kept (no room for the temporary file), the storing pass reads on: a pipe that fits loads,
// one that gives up is refused with the reason. Every pass is the
// same parser, which makes the messages the same by construction.
std::variant<MeshData, ParseError> stream_ascii_checked(SourceStream& in, std::string head,
                                                        std::size_t mark, const std::string& file,
                                                        bool store_first = true) {
  const std::uint64_t most = in.size().value_or(0) / kLeastFacetBytes * kStoredBytesPerTriangle;
  if (in.size() && !in.must_validate(most)) return stream_ascii(in, std::move(head), mark, file);
  // The head's lines are counted before the tee begins: when tee() starts the hold, its rewind
  // comes back to them counted. When it continues a hold() that stopped short (a pipe longer
  // than its count gives), the rewind goes back to where that hold began, whose line state was
  // saved before the head was counted, so the storing pass counts fewer and shorter lines than
  // there are. That is harmless: the validating pass read the same bytes to their end under the
  // true count and passed every cap, so a pass that counts less passes them too (and the line
  // numbers of parse errors are LineBlocks', not the stream's).
  // (A pipe held short is validated first: its rewind comes back to a line count taken before
  // the head, so only a pass that read everything under the true count may go first.)
  const bool store_teed = !in.size() && store_first && !in.must_validate(kStoredBytesPerTriangle);
  const auto use = store_teed ? SourceStream::Tee::Storing : SourceStream::Tee::Validating;
  if (!in.size() && (!in.count_lines(head) || !in.tee(use))) return *in.error();
  if (store_teed) {
    bool gave_up = false;
    auto stored = stream_ascii(in, head, mark, file, true, in.store_budget() / 2, &gave_up);
    if (!gave_up) {
      in.end_tee();
      return stored;
    }
    if (auto e = come_back(in, head, file)) return *e;
    if (!in.tee()) return *in.error();
  }
  auto checked = stream_ascii(in, head, mark, file, false);
  if (std::holds_alternative<ParseError>(checked)) return checked;
  if (auto e = come_back(in, head, file)) return *e;
  return stream_ascii(in, std::move(head), mark, file);
}

// A header of blanks only (spaces, tabs, newlines) is binary by its count only at a size past
// the file cap (its count is at least 0x09090909 triangles), so what follows decides, as
// parse_stl finds: text whose first word begins with "solid" and that holds no NUL byte is
// ASCII STL, anything else a binary file of the wrong size. The blanks up to that word are
// read under the text caps and kept as a count of their newlines (the lines that hold nothing
// else), never held whole; the text from there is streamed as any ASCII STL, and anything
// else read on to its end, unparsed, for its size.
std::variant<MeshData, ParseError> stream_blank_header(SourceStream& in, std::string head,
                                                       const std::string& file) {
  if (!in.count_lines(head)) return *in.error();
  constexpr std::string_view kBlanks = " \t\r\n";
  std::string rest;  // what follows the header, from the start of the first line not blank
  std::size_t newlines = 0;
  std::size_t word = std::string::npos;
  for (;;) {
    word = rest.find_first_not_of(kBlanks);
    if (word != std::string::npos && rest.size() >= word + 5) break;
    if (word == std::string::npos) {
      const std::size_t cut = rest.rfind('\n');
      if (cut != std::string::npos) {
        newlines +=
            static_cast<std::size_t>(std::count(rest.begin(), rest.begin() + cut, '\n')) + 1;
        rest.erase(0, cut + 1);
      }
    }
    const std::size_t got = in.read(rest, in.chunk_bytes());
    if (in.error()) return *in.error();
    if (got == 0) break;
  }
  if (word != std::string::npos && same_word(std::string_view(rest).substr(word, 5), "solid")) {
    in.put_back(std::move(rest));
    in.put_back_newlines(newlines);
    return stream_ascii_checked(in, std::move(head), 0, file);
  }
  for (rest.clear(); in.read(rest, in.chunk_bytes()) > 0;) rest.clear();
  if (in.error()) return *in.error();
  if (auto e = size_error(head, in.bytes_read(), file)) return *e;
  return ParseError{{file, 1, 1}, "the file changed while it was read"};
}

}  // namespace

bool is_binary_stl(std::string_view bytes) { return is_binary_stl(bytes, bytes.size()); }

bool is_binary_stl(std::string_view head, std::uint64_t size) {
  if (head.size() < kHeaderBytes + kCountBytes) return false;
  return kHeaderBytes + kCountBytes + kRecordBytes * std::uint64_t{triangle_count(head)} == size;
}

std::uint64_t binary_stl_size(std::string_view head) {
  return kHeaderBytes + kCountBytes + kRecordBytes * std::uint64_t{triangle_count(head)};
}

bool may_be_binary_stl(std::string_view head) {
  if (head.size() < kHeaderBytes + kCountBytes) return false;
  return triangle_count(head) > 0 && binary_stl_size(head) <= kMaxFileBytes;
}

std::variant<MeshData, ParseError> load_stl(SourceStream& in, const std::string& file_name) {
  std::string head;
  in.read(head, kHeaderBytes + kCountBytes);
  if (in.error()) return *in.error();
  // A header with a NUL byte, or whose first word is not "solid", is binary whatever the size;
  // so is one of exactly the size its count gives. A header that tells ASCII STL is read a
  // block of lines at a time; anything else (a short file, a foreign byte-order mark) is read
  // whole and told apart as parse_stl does.
  std::size_t first = 0;
  while (first < head.size() &&
         std::string_view(" \t\r\n").find(head[first]) != std::string_view::npos) {
    ++first;
  }
  const bool whole_header = head.size() == kHeaderBytes + kCountBytes;
  const auto unmarked = skip_byte_order_mark(head, file_name);
  const bool marked = std::holds_alternative<ParseError>(unmarked) ||
                      std::get<std::string_view>(unmarked).size() != head.size();
  const bool binary_header = head.find('\0') != std::string::npos ||
                             (first + 5 <= head.size() && !starts_with_solid(head));
  const std::uint64_t expected =
      kHeaderBytes + kCountBytes + kRecordBytes * std::uint64_t{triangle_count(head)};
  // A header that is binary whatever the size goes straight on: stream_binary checks its
  // count against the triangle cap before it holds anything.
  if (whole_header && binary_header && !marked) return stream_binary(in, head, file_name);
  // A header of blanks only is told apart by what follows it, never held.
  if (whole_header && first == head.size())
    return stream_blank_header(in, std::move(head), file_name);
  // A pipe or a device whose count gives a size under the file cap may be that binary file:
  // it is held as far as that size and one byte more, then told apart by its size as a
  // regular file is. `longer`: held, and longer than that.
  bool longer = false;
  if (whole_header && !in.size() && expected <= kMaxFileBytes) {
    if (!in.hold(expected - std::min(expected, in.bytes_read()))) return *in.error();
    longer = !in.size();
  }
  if (whole_header && in.size() == expected) return stream_binary(in, head, file_name);
  // After a UTF-8 mark the header is the 84 bytes after it.
  const std::size_t mark = head.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  if (whole_header && mark > 0) {
    in.read(head, mark);
    if (in.error()) return *in.error();
  }
  // A pipe longer than its count gives has a size that is not the count's.
  std::optional<std::uint64_t> text_size;
  if (in.size()) text_size = *in.size() - std::min<std::uint64_t>(*in.size(), mark);
  if (longer) text_size = UINT64_MAX;
  if (whole_header && ascii_header(std::string_view(head).substr(mark), text_size))
    return stream_ascii_checked(in, std::move(head), mark, file_name, !longer);
  // What is left is text by its size (a file whose size is its count's went to stream_binary
  // above, and a file too short for a header is no binary STL): the text caps apply before the
  // rest is read, so that a line too long stops the reading there, not after holding it all.
  // (A regular file that changes while read to the size its count gives is counted all the
  // same.)
  if (!in.count_lines(head)) return *in.error();
  // Read whole to be told apart as parse_stl does (a short file, a foreign byte-order mark).
  if (!in.read_rest(head)) return *in.error();
  return parse_stl(head, file_name);
}

std::variant<MeshData, ParseError> parse_stl(std::string_view bytes, const std::string& file_name) {
  // A file that is not binary by its size is text: its byte-order mark is checked.
  if (!is_binary_stl(bytes)) {
    auto text = skip_byte_order_mark(bytes, file_name);
    if (auto* e = std::get_if<ParseError>(&text)) return std::move(*e);
    bytes = std::get<std::string_view>(text);
  }
  // A NUL byte is never part of ASCII STL, and a binary one nearly always has some (in the
  // triangle count, in small floats): a short binary file beginning with "solid" is binary.
  const bool ascii = starts_with_solid(bytes) && bytes.find('\0') == std::string_view::npos;
  if (is_binary_stl(bytes) || !ascii) return parse_binary(bytes, file_name);
  LineBlocks blocks(bytes);
  BlockWords words(blocks, 1);
  return AsciiStl(words, file_name).run();
}

}  // namespace rt
