// Reading a user's file: the one place rayterm opens the files it is given (scenes, meshes,
// event and ray lists), so that every format reports a missing, unreadable or directory path
// with the same words.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "scene/distinct_count.h"
#include "scene/held_positions.h"
#include "scene/source_location.h"

namespace rt {

// What one file may hold (README, "Limits"): generous for real models (a 10M-triangle scan
// is well under either), small enough that a hostile input is refused long before memory
// runs out. `/dev/zero`, a pipe or a file that grows while read stop at the same caps.
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;  // 2 GiB
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;      // 1 MiB, text formats
// Lines of one text file: far more than a real file of 2 GiB has (two bytes a line), and few
// enough that a line number always fits an int, blank lines included.
inline constexpr int kMaxLines = 1 << 30;

// How much one read asks for: each piece is checked against the caps as it comes.
inline constexpr std::size_t kReadChunkBytes = std::size_t{1} << 22;  // 4 MiB

// How much of a pipe or a device SourceStream::hold keeps in memory; past it, the bytes held
// go to an anonymous temporary file (std::tmpfile: gone when closed, or when rayterm exits).
inline constexpr std::size_t kHoldMemoryBytes = std::size_t{64} << 20;  // 64 MiB
// The same while a storing pass is teed (SourceStream::Tee::Storing): the mesh it stores is
// held beside the bytes, so they spill sooner.
inline constexpr std::size_t kStoringHoldMemoryBytes = std::size_t{16} << 20;  // 16 MiB

// How much a mesh reader may store before it knows that the file is valid: a mesh whose
// counts (or whose file's size) say it could store more is first read through once by the
// same parser storing nothing, so that a file refused at its end never holds its valid part.
// Below it, a refused file holds at most this much (and its vectors' growth), well under
// 256 MB; small and medium files are read once, as before.
inline constexpr std::uint64_t kStoreBudgetBytes = std::uint64_t{128} << 20;  // 128 MiB

struct MeshData;
struct MeshTriangle;

// Where a mesh reader's storing pass puts each triangle it makes, when set, instead of the
// mesh's own triangles: `mesh` is the mesh being stored, with every position read so far. A
// scene's mesh that stands in folds them into its counts and bounds as they come
// (keywords.cpp), so that it never holds them.
using TriangleSink = std::function<void(MeshData& mesh, const MeshTriangle& t)>;

// Every byte of a pipe or a device as it came from the source, kept in an anonymous temporary
// file (std::tmpfile, made with the first byte), so that a scene's mesh from a pipe can stand
// in and be read again once the scene is accepted (SourceStream::open_record): a pipe gives its
// bytes once. It sits below hold() and tee(): whatever passes a reader makes over the stream,
// each byte of the source is kept once, in order. When the bytes cannot all be kept (no
// temporary file, a full disk) the record is lost (lost() says why) and keeps nothing more;
// the reading goes on.
class SourceRecord {
 public:
  SourceRecord() = default;
  ~SourceRecord();
  SourceRecord(const SourceRecord&) = delete;
  SourceRecord& operator=(const SourceRecord&) = delete;
  // Keeps `n` bytes just read from the source, after those kept before.
  // Past `most` bytes in all the record is lost as by a full disk (ReadLimits::record_bytes).
  void keep(const char* bytes, std::size_t n, bool no_temporary_file,
            std::uint64_t most = UINT64_MAX);
  // Why the bytes could not all be kept, or nullopt while they are.
  const std::optional<std::string>& lost() const { return lost_; }
  std::uint64_t size() const { return size_; }
  // Said of a lost record whose mesh must stand in (SceneBuilder::must_stand_in): it cannot be
  // read again, and holding it whole could pass the budget, so its stream stops at its next
  // read with refusal() and the mesh is refused.
  void refuse() { refused_ = true; }
  bool refused() const { return refused_; }
  // "cannot keep the pipe in a temporary file: REASON; a mesh past the store budget …".
  std::string refusal() const;

 private:
  friend class SourceStream;
  void lose(int reason);
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  std::optional<std::string> lost_;
  bool refused_ = false;
};

struct ReadLimits {
  std::uint64_t max_bytes = kMaxFileBytes;
  std::size_t max_line_bytes = kMaxLineBytes;  // 0: no lines (a binary format)
  std::size_t chunk_bytes = kReadChunkBytes;   // tests make it small to try the borders
  int max_lines = kMaxLines;                   // text formats only, as max_line_bytes
  // A format that is binary or text by its content (STL, PLY): no line is counted until its
  // reader knows the file is text and calls SourceStream::count_lines; then both caps apply.
  bool lines_later = false;
  std::size_t hold_memory_bytes = kHoldMemoryBytes;  // tests make it small, to spill
  bool no_temporary_file = false;  // tests: as if the system could make no temporary file
  // Tests: as if the disk were full once a record (below) would pass this many bytes.
  std::uint64_t record_bytes = UINT64_MAX;
  // kStoreBudgetBytes; tests make it 0 to validate every mesh first, or UINT64_MAX never to.
  std::uint64_t store_budget_bytes = kStoreBudgetBytes;
  // Tests: told when a mesh reader begins to store (SourceStream::storing), to show that a
  // file refused by its validating pass stored nothing.
  std::function<void()> on_store = nullptr;
  TriangleSink triangle_sink = nullptr;
  // Asked by a mesh reader before its storing pass, given what its mesh will take at least
  // (`bytes`, from its counts; a welded mesh's positions count nothing, as welding may merge
  // them), when it can keep only the positions its faces name: true when
  // the mesh stands in (its sink folds every triangle), and then the reader keeps those alone,
  // in order (the k-th kept at k, the triangles it sinks indexing them), and tells
  // `positions_left_out` how many it let go, at the end of the pass.
  std::function<bool(std::uint64_t bytes)> stands_in = nullptr;
  std::function<void(std::size_t count)> positions_left_out = nullptr;
  // When set, a pipe or a device keeps every byte read from it there (SourceRecord); ignored
  // for a regular file, which can be read again.
  std::shared_ptr<SourceRecord> record = nullptr;
  // Where a mesh that stands in keeps the positions it keeps, when set (a reader that can
  // keep them there asks SourceStream::held_positions), and how: in memory as far as
  // `held_room_bytes` (what the scene's store budget has left) goes, but at least
  // position_spill.memory_positions of them, the rest in a temporary file, unless
  // no_temporary_file.
  HeldPositions* held_positions = nullptr;
  PositionSpill position_spill = {};
  std::uint64_t held_room_bytes = 0;
  // Where a `smooth on` mesh counts its distinct positions, when set: made empty as each
  // storing pass begins (runs of position_spill.distinct_run_positions, or as many as
  // `distinct_room_bytes` holds). A reader whose mesh stands in (stands_in) adds every position
  // it reads, kept or not; its fold adds those it lets go otherwise.
  DistinctCount* distinct_positions = nullptr;
  std::uint64_t distinct_room_bytes = 0;
};

// A test seam: while one lives, every SourceStream opened on its thread reads in chunks of
// `chunk_bytes` and holds at most `hold_memory_bytes` of a pipe in memory, whatever its opener
// asked, so that a test of a whole load (a scene, its mesh files, an OBJ's .mtl) tries chunk
// borders and the temporary file of every file it reads; with `store_budget_bytes`, every
// stream has that store budget too (0: every mesh validated first), and with `position_spill`,
// a mesh that stands in holds its positions so (small: to reach the temporary file). rayterm
// itself never makes one.
class ReadTuning {
 public:
  ReadTuning(std::size_t chunk_bytes, std::size_t hold_memory_bytes,
             std::optional<std::uint64_t> store_budget_bytes = std::nullopt,
             std::optional<PositionSpill> position_spill = std::nullopt);
  ~ReadTuning();
  ReadTuning(const ReadTuning&) = delete;
  ReadTuning& operator=(const ReadTuning&) = delete;
  // The innermost one alive on this thread, or null.
  static const ReadTuning* current();
  void apply(ReadLimits& limits) const;

 private:
  std::size_t chunk_bytes_;
  std::size_t hold_memory_bytes_;
  std::optional<std::uint64_t> store_budget_bytes_;
  std::optional<PositionSpill> position_spill_;
  const ReadTuning* outer_;
};

// The most a pipe or a device read under `limits` (the ReadTuning seam applied) keeps of its
// bytes in memory while a reader holds them, SourceStream::hold's memory and a storing pass's
// tee beside it: what a mesh that stands in from it leaves out of the room its positions take.
std::uint64_t pipe_memory_bytes(const ReadLimits& limits);

// "2 GiB", "1 MiB", or a count of bytes for the smaller caps tests use: how the messages
// name a cap.
std::string byte_size_text(std::uint64_t bytes);

// What tells that a regular file changed between two readings of it (a mesh that stood in,
// read again): its size and last write time, as std::filesystem gives them (the links
// followed). A file replaced by a FIFO, a device or a directory has none.
struct FileIdentity {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type written;
  bool operator==(const FileIdentity&) const = default;
};
// The identity of the regular file at `path` now, or nullopt when it is not one (or is gone).
std::optional<FileIdentity> regular_file_identity(const std::string& path);

// Told the bytes read so far and the file's size (0 when unknown, as for a pipe) after every
// chunk read (ReadLimits::chunk_bytes) and once at its end; app/ draws it.
using ReadProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;
// The reporter for each file a load reads, asked with the file's path before it is read: a
// scene's mesh files each get their own (app/ names the bar after the file).
using ProgressFor = std::function<ReadProgress(const std::string& path)>;

// The whole of the file at `path` (used as given), or a ParseError located at 1:1 of that
// path. `what` names the file in the message: "cannot open WHAT: REASON" when the file cannot
// be opened (it does not exist, or may not be read), "cannot read WHAT: REASON" when it opens
// but its bytes cannot be read (a directory: "Is a directory"). A caller that reports the
// error elsewhere (at the scene line naming a mesh) keeps the message and moves the location.
// A file beyond `limits` is refused with "cannot read WHAT: …" saying which cap it passed, at
// 1:1 for its size and at the line's start for a line too long; reading stops there. A text
// file (limits.max_line_bytes > 0) has its byte-order mark checked by skip_byte_order_mark.
// The text of a text file, its byte-order mark checked: a UTF-8 one is skipped (the text
// after it); a UTF-16 or UTF-32 one (either byte order) is a ParseError at 1:1 of `file`
// naming the encoding, since rayterm reads UTF-8 (and ASCII) only.
std::variant<std::string_view, ParseError> skip_byte_order_mark(std::string_view text,
                                                                const std::string& file);

// A file read piece by piece under the same caps and messages as read_source_file, so that a
// reader can look at a header before it reads, or makes room for, the body: a device or a
// pipe is then never read further than the header allows.
class SourceStream {
 public:
  // The file at `path`, with read_source_file's checks before opening (a directory, a regular
  // file over the size cap); `what` and the caps as there.
  static std::variant<SourceStream, ParseError> open(const std::string& path,
                                                     std::string_view what = "file",
                                                     const ReadLimits& limits = {},
                                                     const ReadProgress& progress = {});

  // The bytes `record` kept of the pipe or device at `path`, read as a regular file of their
  // size would be (the caps, messages and progress as open's, for `path`). The record gives
  // its bytes once: its temporary file goes with this stream. A lost record is refused with
  // "cannot read WHAT: cannot keep the pipe in a temporary file: REASON".
  static std::variant<SourceStream, ParseError> open_record(SourceRecord& record,
                                                            const std::string& path,
                                                            std::string_view what = "file",
                                                            const ReadLimits& limits = {},
                                                            const ReadProgress& progress = {});

  // Tests: the bytes hold() and tee() keep in memory now (the rest spilled to a file).
  std::size_t held_in_memory() const { return held_.size(); }

  // The file's size when it is a regular file; nullopt for a pipe or a device.
  std::optional<std::uint64_t> size() const { return size_; }
  const std::string& path() const { return path_; }
  std::size_t chunk_bytes() const { return chunk_; }
  // The line cap in force: 0 for a binary file, or one whose lines are not counted yet.
  std::size_t max_line_bytes() const { return line_bytes_; }
  // How the messages name the file ("file", "mesh file 'x.obj'").
  const std::string& what() const { return what_; }
  std::uint64_t bytes_read() const { return done_; }
  // Where in the file the next byte served comes from: the bytes read less those handed back
  // and not served again yet (put_back; a newline handed back counts as one byte). After a
  // rewind to a hold that began with bytes handed back, it is before bytes_read().
  std::uint64_t next_offset() const {
    const std::uint64_t back = pending_newlines_ + (pending_.size() - pending_at_);
    return done_ - std::min(done_, back);
  }
  // ReadLimits::store_budget_bytes: a reader that would store more validates first.
  std::uint64_t store_budget() const { return limits_.store_budget_bytes; }
  std::uint64_t max_bytes() const { return limits_.max_bytes; }  // ReadLimits::max_bytes
  // Whether a mesh predicted to take `bytes` must be validated before it is stored.
  bool must_validate(std::uint64_t bytes) const { return bytes > limits_.store_budget_bytes; }
  // ReadLimits::triangle_sink, or null when there is none.
  const TriangleSink* triangle_sink() const {
    return limits_.triangle_sink ? &limits_.triangle_sink : nullptr;
  }
  // ReadLimits::stands_in: false when there is none.
  bool stands_in(std::uint64_t bytes) const {
    return limits_.stands_in && limits_.stands_in(bytes);
  }
  // ReadLimits::positions_left_out, when set.
  void positions_left_out(std::size_t count) const {
    if (limits_.positions_left_out) limits_.positions_left_out(count);
  }
  // ReadLimits::held_positions made empty, held as this stream's limits say; null when there
  // is none (the reader keeps the positions in its mesh).
  HeldPositions* held_positions() const {
    if (limits_.held_positions) {
      limits_.held_positions->reset(limits_.position_spill, !limits_.no_temporary_file,
                                    limits_.held_room_bytes);
    }
    return limits_.held_positions;
  }
  // Whether a reader may ask stands_in: there is a hook to ask.
  bool may_stand_in() const { return static_cast<bool>(limits_.stands_in); }
  // Said by a mesh reader as its storing pass begins: ReadLimits::distinct_positions made
  // empty, ReadLimits::on_store told.
  void storing() const {
    if (DistinctCount* d = limits_.distinct_positions) {
      d->reset(limits_.position_spill.distinct_run_positions, !limits_.no_temporary_file,
               limits_.distinct_room_bytes);
      d->tell_runs(limits_.position_spill.distinct_runs);
      d->fail_after_reads(limits_.position_spill.distinct_reads);
    }
    if (limits_.on_store) limits_.on_store();
  }
  // ReadLimits::distinct_positions: null when the mesh is not welded.
  DistinctCount* distinct_positions() const { return limits_.distinct_positions; }

  // Appends up to `n` bytes to `out`, reading chunk by chunk; fewer only at the end of the
  // file or on an error (see error()). Returns how many were appended.
  std::size_t read(std::string& out, std::size_t n);
  // Appends the rest of the file to `out` (with room for all of it first when the size is
  // known); false on an error.
  bool read_rest(std::string& out);
  // Whether the file has no byte left: reads one byte to know, appended to `out`.
  bool at_end(std::string& out) { return read(out, 1) == 0; }
  // Switches on the line caps of `limits` for a file opened with lines_later, once its reader
  // knows it is text: `read` (every byte read so far, after a byte-order mark) is counted
  // first, then each chunk as it comes. False when a cap is passed already (see error()).
  bool count_lines(std::string_view read);
  // Back to the first byte of a regular file, for a second pass over it (a count, then the
  // parse): the caps and the progress start again. For a pipe or a device held whole, back
  // to where hold() began (see there); for one teed, to where tee() began. False for a pipe
  // or a device not held (nothing done), after an error, or when the system cannot seek
  // (then error() says why).
  bool rewind();
  // Makes a pipe or a device what a regular file is for a reader that needs two passes or the
  // size before it makes room: reads it on to its end, under the caps in force, and holds the
  // bytes (kHoldMemoryBytes in memory, the rest in a temporary file); then size() is known and
  // the next reads serve the held bytes. rewind() goes back to where the hold began, the bytes
  // handed back then served again: the first byte, for a reader that handed back all it read
  // (or newlines for lines it dropped). At most `most` bytes past those read are held: a source
  // with more is held no further (most + 1 bytes, to know), its size() stays nullopt and the reads
  // go on from it. Nothing is done for a regular file or a second time. False on an error (see
  // error()): a cap passed, the system's reason, or no temporary file ("cannot hold the pipe in a
  // temporary file: REASON").
  bool hold(std::uint64_t most = UINT64_MAX);
  // Makes a pipe or a device readable again from where the reading stands, without reading
  // ahead: from here on every byte read from the source is kept as hold() keeps them (memory,
  // then the temporary file), as it is handed out. A validating pass then reads the live pipe
  // and stops where its parser stops (an error is reported at once, the pipe not read
  // further), and rewind() comes back here, the bytes kept served first, then the source's
  // from where the pass stopped. Continues a hold() that stopped short of the end (rewind()
  // then comes back to where that hold began). Nothing is done for a regular file or a pipe
  // held whole (rewind() works already). False after an error.
  // Tee::Storing, for a storing pass that comes back only if it gives up: the bytes spill
  // past kStoringHoldMemoryBytes, and when they cannot be kept (no temporary file, a full
  // disk) the tee ends and the pass reads on; the reason is error() only once rewind() is
  // asked for.
  enum class Tee { Validating, Storing };
  bool tee(Tee use = Tee::Validating);
  // Stops keeping the bytes read (a validating pass that failed reads no more that it needs
  // again): the bytes kept go once served, and rewind() is refused from then on.
  void end_tee();
  // Hands back bytes read from this stream (a prefix looked at to tell the format): the next
  // reads serve them first, before reading on. They are not counted or checked again.
  void put_back(std::string bytes);
  // Hands back `n` newlines, served before the bytes put back: blank and comment lines read
  // while telling the format, kept as a count, not as bytes.
  void put_back_newlines(std::size_t n) { pending_newlines_ += n; }

  // What stopped the reading: a cap passed ("cannot read WHAT: larger than …", or a line too
  // long at its line), or the system's reason. nullopt while the reading goes well.
  const std::optional<ParseError>& error() const { return error_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const;
  };
  SourceStream() = default;
  // A stream not yet opened: its path, words, limits (with the ReadTuning seam applied) and
  // progress, as open and open_record begin.
  SourceStream(const std::string& path, std::string_view what, const ReadLimits& limits,
               const ReadProgress& progress);
  ParseError fail(std::string_view step, const std::string& reason, int line = 1) const;
  // Counts `n` bytes just read against the line caps in force; false (error() set) past one.
  bool count(const char* bytes, std::size_t n);
  // Up to `want` bytes from where the reading stands, to `out`: the held bytes first, then
  // the source's. 0 at the end, or on an error (error() set).
  std::size_t fetch(char* out, std::size_t want);
  std::size_t read_source(char* out, std::size_t want);
  // Adds `bytes` to the held ones, spilling to a temporary file past the memory threshold.
  bool store(std::string_view bytes);
  // tee(): keeps `n` bytes just read from the source after the held ones, as served.
  bool keep(const char* bytes, std::size_t n);
  bool rewind_held();

  std::unique_ptr<std::FILE, Closer> file_;
  std::string path_;
  std::string what_;
  ReadLimits limits_;
  ReadProgress progress_;
  std::optional<std::uint64_t> size_;
  std::size_t chunk_ = kReadChunkBytes;
  std::size_t line_bytes_ = kMaxLineBytes;  // the line cap in force (0: lines not counted)
  std::uint64_t done_ = 0;
  int line_ = 1;                 // the line structure read so far, for the line cap
  std::size_t line_length_ = 0;  // bytes of the open line
  bool ended_ = false;
  // Bytes of a UTF-8 mark at the first byte still to be left out of the line count: after a
  // rewind, a file whose lines were counted from after its mark (ReadLimits::lines_later).
  std::size_t mark_uncounted_ = 0;
  std::string pending_;         // bytes handed back by put_back, served first,
  std::size_t pending_at_ = 0;  // from here on (not erased piece by piece: that is quadratic)
  std::size_t pending_newlines_ = 0;  // newlines handed back, served before pending_
  // What hold() read ahead: in memory (held_, served from held_at_ on) or in a temporary file
  // (spill_, read from its start), served after the bytes handed back.
  std::string held_;
  std::size_t held_at_ = 0;
  std::unique_ptr<std::FILE, Closer> spill_;
  bool spill_served_ = false;  // every byte of spill_ read
  bool holding_ = false;       // hold() was called
  bool filling_ = false;       // hold() is reading ahead: fetch reads the source
  bool source_ended_ = false;  // the source has no byte past the held ones
  bool teeing_ = false;        // tee() keeps what fetch reads from the source
  bool tee_storing_ = false;   // for a storing pass (Tee::Storing)
  std::optional<ParseError> tee_lost_;      // why a storing pass's tee ended, for rewind()
  std::optional<std::uint64_t> teed_size_;  // the source's size, when it ended while teed
  // Where the reading stood when hold() began, to come back to on rewind().
  struct HoldStart {
    std::uint64_t done = 0;
    int line = 1;
    std::size_t line_length = 0;
    std::string pending;
    std::size_t pending_newlines = 0;
  };
  HoldStart hold_start_;
  std::optional<ParseError> error_;
};

std::variant<std::string, ParseError> read_source_file(const std::string& path,
                                                       std::string_view what = "file",
                                                       const ReadLimits& limits = {},
                                                       const ReadProgress& progress = {});

}  // namespace rt
