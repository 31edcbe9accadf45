// The command table of the device build (tc-bench): the same command line and options as
// terracast, with only the commands that need no GDAL, OpenImageIO or GLFW — the full binary's
// shared-library closure (~370 MB) cannot travel to the GPU device (64 MiB per call).
#include "app/cli/CommandLine.h"

namespace tc::cli {

const std::vector<CommandDecl>& commands() {
  static const std::vector<CommandDecl> cmds = {benchCommand()};
  return cmds;
}

}  // namespace tc::cli
