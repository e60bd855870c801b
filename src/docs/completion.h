// The shell completions of rayterm, written from the option table (app/cli.h), the
// subcommands (docs/commands.h) and the benchmarks: subcommands, each subcommand's options,
// the named values of --color, --cells and --quality, files for FILE values, and scene
// files by their endings for SCENE. Pure: the scripts' text out.
#pragma once

#include <string>

namespace rt {

// For bash-completion: defines _rayterm and registers it with `complete -F`.
std::string bash_completion();

// For zsh's compsys: the body of _rayterm (#compdef rayterm).
std::string zsh_completion();

}  // namespace rt
