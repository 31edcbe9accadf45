#pragma once
// The command line: every command and its options declared once (name, value, unit, default,
// help), parsed by CLI11, which generates `--help` for the program and each command. The render
// options come from the options model (app/render/RenderOptions.h). A command receives the
// parsed line as Args; the render options as render::RenderOptions through renderOptionsFrom.

#include <string>
#include <vector>

#include "app/cli/Args.h"
#include "app/render/RenderOptions.h"

namespace tc::cli {

/// One option of a command that is not a render option.
struct OptionDecl {
  const char* name;   ///< "--range", "-o"
  const char* value;  ///< what it takes ("M", "FILE"); nullptr for a flag
  const char* unit;   ///< "m", "s", "" for none
  const char* def;    ///< default shown in the help ("" for none)
  const char* help;
};

struct CommandDecl {
  const char* name;
  const char* summary;      ///< one line, in `terracast --help`
  const char* positionals;  ///< "STORE", "SRC", "" for none
  const char* positionalHelp;
  int minPositionals = 0, maxPositionals = 0;
  std::vector<OptionDecl> options;
  unsigned renderScope = 0;           ///< render options it takes (render::kCli) or 0
  int (*run)(const Args&) = nullptr;  ///< null: only its subcommands run
  const char* footer = "";            ///< extra help text (formats, examples)
  /// `terracast bench views ...`: each with its own positionals, options and --help. A word
  /// that names a subcommand is taken as one, never as this command's positional.
  std::vector<CommandDecl> subcommands = {};
  /// A group of the render options it does not take (neither listed nor accepted): "streaming"
  /// for a command that casts with every level in memory.
  const char* skipGroup = nullptr;
};

/// `terracast bench` with its subcommands views, shading and refine (also in the device build).
CommandDecl benchCommand();
/// `build` for synthetic: specs only: the device build's builder (no GDAL).
CommandDecl buildSyntheticCommand();
/// Every command, in help order (app/cli/Commands.cpp; the device build's
/// app/bench/DeviceCommands.cpp).
const std::vector<CommandDecl>& commands();
/// The program's name and the last lines of its --help (the device build says what it lacks).
const char* programName();
const char* programFooter();

/// The program: parses argv, prints help/version or runs a command; returns the exit status
/// (0 ok, 1 a one-line error on stderr).
int runCommandLine(int argc, char** argv);

/// The render options a command line gave (table order, each checked), over the defaults.
render::RenderOptions renderOptionsFrom(const Args& a);

/// "terracast 0.4-12-gabc1234" (git describe at build time).
const char* version();

}  // namespace tc::cli
