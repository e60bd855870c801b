// Writing rayterm's results (--out, --image, standard output) so that a fault is reported and
// never leaves half a file behind: a regular file is written to a temporary beside it and
// renamed over it only once every byte is on disk.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rt {

// Writes `bytes` to `path`. A regular file (or a new one) is replaced whole or not at all: the
// bytes go to a temporary file in the same folder, which is renamed to `path` after a
// successful write and close, and removed after a failure. A path that names something else
// (a device such as /dev/full or /dev/null, a named pipe) is written in place. A symbolic
// link is followed, as the shell's `>` does: the link stays, the file it names is replaced
// (or created, for a dangling link), and a loop of links is refused ("Too many levels of
// symbolic links"). Returns nullopt on success, or the reason of the C library ("No space
// left on device").
std::optional<std::string> write_file_replacing(const std::string& path, std::string_view bytes);

// Writes all of `bytes` to standard output, retrying on EINTR and partial writes; nullopt on
// success or the reason (a closed pipe: "Broken pipe", once SIGPIPE is ignored).
std::optional<std::string> write_standard_output(std::string_view bytes);

// The same for standard error, for what rayterm prints there on request (--stats), so that
// a failure there is reported as one on standard output is.
std::optional<std::string> write_standard_error(std::string_view bytes);

// A reader that goes away (`rayterm render | head -c1`) becomes a write error (EPIPE), and a
// write past the file size limit (`ulimit -f`: --out, or a pipe mesh's temporary file) one
// of EFBIG, each reported (exit status 1, or the mesh's error) instead of a silent death by
// SIGPIPE or SIGXFSZ.
void ignore_write_fault_signals();

}  // namespace rt
