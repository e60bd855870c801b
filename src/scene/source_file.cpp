// Files into bytes, with the reasons of the C library.
#include "scene/source_file.h"

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace rt {

namespace {

// The line structure of the bytes read so far: which line is open and how long it is. Lines
// are found with memchr, and an empty line without a call, so that neither long lines nor
// many blank ones cost more than a pass over their bytes.
struct LineCounter {
  enum Result { Ok, LineTooLong, TooManyLines };
  int line = 1;
  std::size_t length = 0;
  // Counts `chunk` against a line of at most `max` bytes (0: no limit, and no line count)
  // and at most `max_lines` lines; stops at the first cap passed.
  Result add(const char* chunk, std::size_t n, std::size_t max, int max_lines) {
    if (max == 0) return Ok;
    const char* const end = chunk + n;
    for (const char* at = chunk; at < end;) {
      if (line > max_lines) return TooManyLines;  // a byte on the line after the last allowed
      const char* stop = at;
      if (*at != '\n') {
        const void* found = std::memchr(at, '\n', static_cast<std::size_t>(end - at));
        stop = found ? static_cast<const char*>(found) : end;
        length += static_cast<std::size_t>(stop - at);
        if (length > max) return LineTooLong;
        if (!found) break;
      }
      ++line;
      length = 0;
      at = stop + 1;
    }
    return Ok;
  }
};

struct ByteOrderMark {
  std::string_view bytes;
  const char* encoding;
};

// UTF-32 before UTF-16: FF FE 00 00 begins with FF FE.
constexpr ByteOrderMark kForeignMarks[] = {
    {{"\xFF\xFE\x00\x00", 4}, "UTF-32 (little-endian)"},
    {{"\x00\x00\xFE\xFF", 4}, "UTF-32 (big-endian)"},
    {{"\xFF\xFE", 2}, "UTF-16 (little-endian)"},
    {{"\xFE\xFF", 2}, "UTF-16 (big-endian)"},
};

}  // namespace

namespace {
thread_local const ReadTuning* current_tuning = nullptr;
}  // namespace

ReadTuning::ReadTuning(std::size_t chunk_bytes, std::size_t hold_memory_bytes,
                       std::optional<std::uint64_t> store_budget_bytes,
                       std::optional<PositionSpill> position_spill)
    : chunk_bytes_(chunk_bytes),
      hold_memory_bytes_(hold_memory_bytes),
      store_budget_bytes_(store_budget_bytes),
      position_spill_(position_spill),
      outer_(current_tuning) {
  current_tuning = this;
}

ReadTuning::~ReadTuning() { current_tuning = outer_; }

const ReadTuning* ReadTuning::current() { return current_tuning; }

void ReadTuning::apply(ReadLimits& limits) const {
  limits.chunk_bytes = chunk_bytes_;
  limits.hold_memory_bytes = hold_memory_bytes_;
  if (store_budget_bytes_) limits.store_budget_bytes = *store_budget_bytes_;
  if (position_spill_) limits.position_spill = *position_spill_;
}

std::optional<FileIdentity> regular_file_identity(const std::string& path) {
  std::error_code e;
  if (!std::filesystem::is_regular_file(path, e)) return std::nullopt;
  FileIdentity id;
  id.size = std::filesystem::file_size(path, e);
  if (e) return std::nullopt;
  id.written = std::filesystem::last_write_time(path, e);
  if (e) return std::nullopt;
  return id;
}

std::string byte_size_text(std::uint64_t bytes) {
  if (bytes >= (1u << 30) && bytes % (1u << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

std::variant<std::string_view, ParseError> skip_byte_order_mark(std::string_view text,
                                                                const std::string& file) {
  if (text.starts_with("\xEF\xBB\xBF")) return text.substr(3);
  for (const ByteOrderMark& mark : kForeignMarks) {
    if (text.starts_with(mark.bytes)) {
      return ParseError{{file, 1, 1}, "the file is in " + std::string(mark.encoding) +
                                          " (by its byte-order mark): rayterm reads UTF-8 text; "
                                          "convert it, e.g. with iconv -t UTF-8"};
    }
  }
  return text;
}

void SourceStream::Closer::operator()(std::FILE* f) const { std::fclose(f); }

SourceRecord::~SourceRecord() {
  if (file_) std::fclose(file_);
}

void SourceRecord::lose(int reason) {
  lost_ = std::error_code(reason != 0 ? reason : EIO, std::generic_category()).message();
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

std::string SourceRecord::refusal() const {
  return "cannot keep the pipe in a temporary file: " + lost_.value_or("unknown reason") +
         "; a mesh past the store budget from a pipe needs one (give it as a regular file)";
}

void SourceRecord::keep(const char* bytes, std::size_t n, bool no_temporary_file,
                        std::uint64_t most) {
  if (lost_ || n == 0) return;
  if (n > most || size_ > most - n) return lose(ENOSPC);
  errno = 0;
  if (!file_) {
    if (no_temporary_file) return lose(ENOSPC);
    file_ = std::tmpfile();
    if (!file_) return lose(errno);
  }
  if (std::fwrite(bytes, 1, n, file_) != n) return lose(errno);
  size_ += n;
}

std::uint64_t pipe_memory_bytes(const ReadLimits& limits) {
  ReadLimits tuned = limits;
  if (const ReadTuning* tuning = ReadTuning::current()) tuning->apply(tuned);
  const std::uint64_t hold = tuned.hold_memory_bytes;
  return hold + std::min<std::uint64_t>(hold, kStoringHoldMemoryBytes);
}

SourceStream::SourceStream(const std::string& path, std::string_view what,
                           const ReadLimits& limits, const ReadProgress& progress)
    : path_(path), what_(what), limits_(limits), progress_(progress) {
  if (const ReadTuning* tuning = ReadTuning::current()) tuning->apply(limits_);
  chunk_ = std::max<std::size_t>(limits_.chunk_bytes, 1);
  line_bytes_ = limits.lines_later ? 0 : limits.max_line_bytes;
}

std::variant<SourceStream, ParseError> SourceStream::open_record(SourceRecord& record,
                                                                 const std::string& path,
                                                                 std::string_view what,
                                                                 const ReadLimits& limits,
                                                                 const ReadProgress& progress) {
  ReadLimits own = limits;
  own.record = nullptr;
  SourceStream s(path, what, own, progress);
  const auto lost = [&](int reason) {
    if (!record.lost_) record.lose(reason);
    return s.fail("cannot read", "cannot keep the pipe in a temporary file: " + *record.lost_);
  };
  if (record.lost_) return lost(0);
  // A pipe that gave no byte made no file: an empty one reads the same.
  errno = 0;
  if (!record.file_) record.file_ = std::tmpfile();
  if (!record.file_) return lost(errno);
  errno = 0;
  if (std::fflush(record.file_) != 0 || std::fseek(record.file_, 0, SEEK_SET) != 0) {
    return lost(errno);
  }
  s.file_.reset(std::exchange(record.file_, nullptr));
  std::setvbuf(s.file_.get(), nullptr, _IONBF, 0);
  s.size_ = record.size_;
  return s;
}

ParseError SourceStream::fail(std::string_view step, const std::string& reason, int line) const {
  return ParseError{{path_, line, 1}, std::string(step) + " " + what_ + ": " + reason};
}

std::variant<SourceStream, ParseError> SourceStream::open(const std::string& path,
                                                          std::string_view what,
                                                          const ReadLimits& limits,
                                                          const ReadProgress& progress) {
  SourceStream s(path, what, limits, progress);
  // A directory opens without complaint on some systems and fails only when read: say so
  // before opening, the same way everywhere. A regular file too large is refused unread.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    return s.fail("cannot read", std::make_error_code(std::errc::is_a_directory).message());
  }
  if (std::filesystem::is_regular_file(path, ignored)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ignored);
    if (!ignored && size > limits.max_bytes) {
      return s.fail("cannot read", "larger than " + byte_size_text(limits.max_bytes) +
                                       ", the largest file rayterm reads");
    }
    if (!ignored) s.size_ = size;
  }
  errno = 0;
  s.file_.reset(std::fopen(path.c_str(), "rb"));
  if (!s.file_) {
    return s.fail("cannot open", std::error_code(errno, std::generic_category()).message());
  }
  // Reads go straight to the caller's buffer: no copy, and a pipe is read no further than
  // asked (a reader that stops after a header leaves the rest unread).
  std::setvbuf(s.file_.get(), nullptr, _IONBF, 0);
  return s;
}

void SourceStream::put_back(std::string bytes) {
  // The newlines are served first: bytes handed back after them would have to come before.
  assert(pending_newlines_ == 0);
  pending_ = std::move(bytes) + pending_.substr(pending_at_);
  pending_at_ = 0;
}

std::size_t SourceStream::read(std::string& out, std::size_t n) {
  // A refused record stops the reading at once, bytes handed back or held included.
  if (limits_.record && limits_.record->refused()) {
    if (!error_) error_ = fail("cannot read", limits_.record->refusal());
    return 0;
  }
  // So do positions of a mesh that stands in that cannot be read back from their temporary
  // file: nothing read after them could be folded.
  if (limits_.held_positions && limits_.held_positions->error()) {
    if (!error_) {
      error_ = fail("cannot read", "its positions cannot be read back from a temporary file: " +
                                       *limits_.held_positions->error());
    }
    return 0;
  }
  // Devices, pipes and files that grow are read up to the same caps, never further: each
  // chunk is checked before the next is read.
  const std::size_t newlines = std::min(n, pending_newlines_);
  out.append(newlines, '\n');
  pending_newlines_ -= newlines;
  std::size_t got = newlines + std::min(n - newlines, pending_.size() - pending_at_);
  out.append(pending_, pending_at_, got - newlines);
  pending_at_ += got - newlines;
  if (pending_at_ == pending_.size()) {
    pending_ = std::string();  // all served: its memory goes
    pending_at_ = 0;
  }
  while (got < n && !ended_ && !error_) {
    std::size_t want = std::min(n - got, chunk_);
    // A regular file needs room for no more than its bytes left and one more, which finds
    // its end or that it grew: a small file is not given (and zero-filled) a whole chunk.
    if (size_ && *size_ >= done_) {
      want = static_cast<std::size_t>(std::min<std::uint64_t>(want, *size_ - done_ + 1));
    }
    const std::size_t before = out.size();
    out.resize(before + want);
    const std::size_t k = fetch(out.data() + before, want);
    out.resize(before + k);
    if (k == 0) {
      ended_ = true;
      if (progress_) progress_(done_, size_.value_or(0));
      break;
    }
    done_ += k;
    got += k;
    if (done_ > limits_.max_bytes) {
      error_ = fail("cannot read", "larger than " + byte_size_text(limits_.max_bytes) +
                                       ", the largest file rayterm reads");
      break;
    }
    if (!count(out.data() + before, k)) break;
    if (progress_) progress_(done_, size_.value_or(0));  // once a chunk
  }
  return got;
}

std::size_t SourceStream::fetch(char* out, std::size_t want) {
  if (filling_) return read_source(out, want);
  if (held_at_ < held_.size()) {
    const std::size_t k = std::min(want, held_.size() - held_at_);
    std::memcpy(out, held_.data() + held_at_, k);
    held_at_ += k;
    return k;
  }
  if (spill_ && !spill_served_) {
    errno = 0;
    const std::size_t k = std::fread(out, 1, want, spill_.get());
    if (k > 0) return k;
    if (std::ferror(spill_.get()) != 0) {
      error_ = fail("cannot read", "cannot hold the pipe in a temporary file: " +
                                       std::error_code(errno, std::generic_category()).message());
      return 0;
    }
    spill_served_ = true;
  }
  if (source_ended_) return 0;
  const std::size_t k = read_source(out, want);
  if (!teeing_ || error_) return k;
  // Teed: what the source gives is kept; its end is its size, for a rewind.
  if (k == 0) {
    source_ended_ = true;
    teed_size_ = done_;
    return 0;
  }
  return keep(out, k) ? k : 0;
}

bool SourceStream::keep(const char* bytes, std::size_t n) {
  // The temporary file was read to its end (or only written): the new bytes go after it.
  errno = 0;
  if (spill_ && std::fseek(spill_.get(), 0, SEEK_END) != 0) {
    error_ = fail("cannot read", "cannot hold the pipe in a temporary file: " +
                                     std::error_code(errno, std::generic_category()).message());
  }
  if (!error_ && store(std::string_view(bytes, n))) {
    // Kept as served: the reading goes on from the source.
    held_at_ = held_.size();
    spill_served_ = true;
    return true;
  }
  if (!tee_storing_) return false;
  // A storing pass reads on without the bytes kept (every one was served: the source is read
  // only then); a rewind asked for later is refused with the reason.
  tee_lost_ = std::move(error_);
  error_.reset();
  teeing_ = false;
  tee_storing_ = false;
  held_ = std::string();
  held_at_ = 0;
  spill_.reset();
  return true;
}

bool SourceStream::tee(Tee use) {
  if (error_) return false;
  if (size_) return true;
  tee_storing_ = use == Tee::Storing;
  if (!holding_) {
    holding_ = true;
    hold_start_ = {done_, line_, line_length_, pending_.substr(pending_at_), pending_newlines_};
  }
  teeing_ = true;
  return true;
}

void SourceStream::end_tee() {
  if (!teeing_) return;
  teeing_ = false;
  tee_storing_ = false;
  teed_size_.reset();
  // The bytes kept go at once when all are served (as they are once the teed pass read on
  // past them), else as they are (a rewind is refused either way: size_ stays unknown).
  if (held_at_ == held_.size() && (!spill_ || spill_served_)) {
    held_ = std::string();
    held_at_ = 0;
    spill_.reset();
  }
}

std::size_t SourceStream::read_source(char* out, std::size_t want) {
  errno = 0;
  const std::size_t k = std::fread(out, 1, want, file_.get());
  if (k == 0 && std::ferror(file_.get()) != 0) {
    error_ = fail("cannot read", std::error_code(errno, std::generic_category()).message());
  }
  // Every byte of a pipe comes through here once, whatever hold() and tee() do above.
  if (limits_.record && !size_) {
    limits_.record->keep(out, k, limits_.no_temporary_file, limits_.record_bytes);
  }
  return k;
}

bool SourceStream::store(std::string_view bytes) {
  // A storing pass holds its mesh beside the bytes; a pipe with a record has every byte in its
  // file already, beside a mesh kept up to the budget: both spill sooner.
  const bool record = limits_.record && !limits_.record->lost();
  const std::size_t memory = tee_storing_ || record
                                 ? std::min(limits_.hold_memory_bytes, kStoringHoldMemoryBytes)
                                 : limits_.hold_memory_bytes;
  if (!spill_ && held_.size() + bytes.size() <= memory) {
    held_.append(bytes);
    return true;
  }
  // Past the memory threshold, the bytes held so far and the rest go to a temporary file.
  errno = 0;
  if (!spill_) {
    if (!limits_.no_temporary_file) spill_.reset(std::tmpfile());
    if (limits_.no_temporary_file) errno = ENOSPC;
    if (spill_ && std::fwrite(held_.data(), 1, held_.size(), spill_.get()) == held_.size()) {
      held_ = std::string();
    } else {
      spill_.reset();
    }
  }
  if (!spill_ || std::fwrite(bytes.data(), 1, bytes.size(), spill_.get()) != bytes.size()) {
    const int reason = errno != 0 ? errno : EIO;
    error_ = fail("cannot read", "cannot hold the pipe in a temporary file: " +
                                     std::error_code(reason, std::generic_category()).message());
    return false;
  }
  return true;
}

bool SourceStream::hold(std::uint64_t most) {
  if (error_) return false;
  if (size_ || holding_) return true;
  holding_ = true;
  hold_start_ = {done_, line_, line_length_, pending_.substr(pending_at_), pending_newlines_};
  // Read on from the source alone, with its caps and progress, the bytes handed back aside.
  std::string pending = std::exchange(pending_, std::string());
  const std::size_t pending_at = std::exchange(pending_at_, 0);
  const std::size_t newlines = std::exchange(pending_newlines_, 0);
  std::string piece;
  std::uint64_t held = 0;
  bool whole = false;
  filling_ = true;
  while (!error_) {
    // One byte more than `most`, to know whether the source has more.
    const std::uint64_t left = most - held;
    const std::size_t want = left >= chunk_ ? chunk_ : static_cast<std::size_t>(left) + 1;
    piece.clear();
    const std::size_t got = read(piece, want);
    if (error_ || !store(piece)) break;
    held += got;
    if (got < want) {
      whole = true;
      break;
    }
    if (held > most) break;
  }
  filling_ = false;
  if (error_) return false;
  if (whole) size_ = done_;
  source_ended_ = whole;
  errno = 0;
  if (spill_ && (std::fflush(spill_.get()) != 0 || std::fseek(spill_.get(), 0, SEEK_SET) != 0)) {
    error_ = fail("cannot read",
                  "cannot hold the pipe in a temporary file: " +
                      std::error_code(errno != 0 ? errno : EIO, std::generic_category()).message());
    return false;
  }
  // Back to where the reading stood: the held bytes are read (and counted) as they come.
  pending_ = std::move(pending);
  pending_at_ = pending_at;
  pending_newlines_ = newlines;
  done_ = hold_start_.done;
  line_ = hold_start_.line;
  line_length_ = hold_start_.line_length;
  ended_ = false;
  return true;
}

bool SourceStream::count(const char* bytes, std::size_t n) {
  // A mark left out of the count on the first pass is left out again.
  constexpr std::string_view kMark = "\xEF\xBB\xBF";
  while (mark_uncounted_ > 0 && n > 0 && *bytes == kMark[kMark.size() - mark_uncounted_]) {
    ++bytes;
    --n;
    --mark_uncounted_;
  }
  if (n > 0) mark_uncounted_ = 0;
  LineCounter lines{line_, line_length_};
  const LineCounter::Result counted = lines.add(bytes, n, line_bytes_, limits_.max_lines);
  line_ = lines.line;
  line_length_ = lines.length;
  if (counted == LineCounter::LineTooLong) {
    error_ = fail("cannot read",
                  "line " + std::to_string(line_) + " is longer than " +
                      byte_size_text(line_bytes_) + ", the longest line rayterm reads",
                  line_);
    return false;
  }
  if (counted == LineCounter::TooManyLines) {
    error_ = fail("cannot read",
                  "more than " + std::to_string(limits_.max_lines) +
                      " lines, the most rayterm reads in one file",
                  line_);
    return false;
  }
  return true;
}

bool SourceStream::count_lines(std::string_view read) {
  if (error_) return false;
  if (line_bytes_ > 0 || !limits_.lines_later) return true;
  line_bytes_ = limits_.max_line_bytes;
  return count(read.data(), read.size());
}

bool SourceStream::rewind_held() {
  held_at_ = 0;
  if (spill_) {
    errno = 0;
    if (std::fseek(spill_.get(), 0, SEEK_SET) != 0) {
      error_ = fail("cannot read", std::error_code(errno, std::generic_category()).message());
      return false;
    }
    std::clearerr(spill_.get());
    spill_served_ = false;
  }
  pending_ = hold_start_.pending;
  pending_at_ = 0;
  pending_newlines_ = hold_start_.pending_newlines;
  done_ = hold_start_.done;
  line_ = hold_start_.line;
  line_length_ = hold_start_.line_length;
  ended_ = false;
  return true;
}

bool SourceStream::rewind() {
  if (error_) return false;
  if (tee_lost_) {
    error_ = tee_lost_;
    return false;
  }
  if (teeing_) {
    // Back to where tee() began; the source, if it did not end, is read on after the bytes
    // kept, no longer kept.
    teeing_ = false;
    tee_storing_ = false;
    size_ = teed_size_;
    return rewind_held();
  }
  if (!size_) return false;
  if (holding_) return rewind_held();
  errno = 0;
  if (std::fseek(file_.get(), 0, SEEK_SET) != 0) {
    error_ = fail("cannot read", std::error_code(errno, std::generic_category()).message());
    return false;
  }
  std::clearerr(file_.get());
  pending_ = std::string();
  pending_at_ = 0;
  pending_newlines_ = 0;
  done_ = 0;
  line_ = 1;
  line_length_ = 0;
  ended_ = false;
  // Lines counted once the reader knew the file was text were counted after its mark.
  mark_uncounted_ = limits_.lines_later && line_bytes_ > 0 ? 3 : 0;
  return true;
}

bool SourceStream::read_rest(std::string& out) {
  // A file of known size gets its room at once, so the text is not copied as it grows; the
  // room includes the last read, which finds its end.
  if (size_ && *size_ > done_)
    out.reserve(out.size() + pending_newlines_ + (pending_.size() - pending_at_) +
                static_cast<std::size_t>(*size_ - done_) + chunk_);
  while (read(out, chunk_) > 0) {
  }
  return !error_;
}

std::variant<std::string, ParseError> read_source_file(const std::string& path,
                                                       std::string_view what,
                                                       const ReadLimits& limits,
                                                       const ReadProgress& progress) {
  auto opened = SourceStream::open(path, what, limits, progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  SourceStream& in = std::get<SourceStream>(opened);
  std::string text;
  if (!in.read_rest(text)) return *in.error();
  if (limits.max_line_bytes > 0 && !limits.lines_later) {
    auto checked = skip_byte_order_mark(text, path);
    if (auto* e = std::get_if<ParseError>(&checked)) return std::move(*e);
    text.erase(0, text.size() - std::get<std::string_view>(checked).size());
  }
  return text;
}

}  // namespace rt
