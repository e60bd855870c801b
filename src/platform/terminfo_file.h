// Finding and reading a terminal's compiled terminfo entry, where ncurses looks for it
// (terminfo(5), "Fetching Compiled Descriptions"). Parsing it is input/terminfo.h's job.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rt {

// The environment variables the search reads; nullopt when unset.
struct TerminfoEnvironment {
  std::optional<std::string> terminfo;       // $TERMINFO: one directory, searched first
  std::optional<std::string> home;           // $HOME: then ~/.terminfo
  std::optional<std::string> terminfo_dirs;  // $TERMINFO_DIRS: ':'-separated; "" = defaults
};

// This process's environment.
TerminfoEnvironment terminfo_environment();

// The files that may hold the entry of terminal `name`, in search order: each directory
// ($TERMINFO, ~/.terminfo, $TERMINFO_DIRS, /etc/terminfo, /lib/terminfo,
// /usr/share/terminfo) in both layouts, by first letter (x/xterm) and by its hex code
// (78/xterm). Empty for a name that could leave the directory (empty, '/', leading '.').
std::vector<std::string> terminfo_paths(std::string_view name, const TerminfoEnvironment& env);

// The bytes of the first of terminfo_paths that is a regular file of at most `max_bytes`
// bytes; nullopt when there is none.
std::optional<std::string> read_terminfo_entry(std::string_view name,
                                               const TerminfoEnvironment& env,
                                               std::size_t max_bytes);

}  // namespace rt
