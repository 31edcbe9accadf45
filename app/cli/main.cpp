// terracast: one binary, one subcommand per job (DESIGN.md "Commands"; app/cli/Commands.cpp).
#include "app/cli/CommandLine.h"

int main(int argc, char** argv) { return tc::cli::runCommandLine(argc, argv); }
