// The command table of the device build (terracast-device): the same program, command line and
// options as terracast, with only the commands that need no GDAL, OpenImageIO or GLFW — the full
// binary's shared-library closure (~370 MB) cannot travel to the GPU device (64 MiB per call).
#include "app/cli/CommandLine.h"

namespace tc::cli {

const char* programName() { return "terracast-device"; }

const char* programFooter() {
  return "The device build of terracast: bench (flights, views, shading, refine) and build (synthetic: specs\n"
         "only). It lacks render, view and info, and reads no rasters or images (no GDAL, OpenImageIO or GLFW).\n"
         "Run 'terracast-device COMMAND --help' for a command's options.";
}

const std::vector<CommandDecl>& commands() {
  static const std::vector<CommandDecl> cmds = {buildSyntheticCommand(), benchCommand()};
  return cmds;
}

}  // namespace tc::cli
