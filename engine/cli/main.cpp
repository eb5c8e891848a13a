// main.cpp - the `wholetone` CLI entry point: global flags and dispatch.
// Exit status: 0 success, 2 on any error (one line on stderr), 1 never.
#include <cstdio>
#include <string>
#include <vector>

#include "cli.h"
#include "wholetone/core/version.h"

namespace {

void printUsage() {
  std::printf("wholetone %s - artistic thresholding and region-growth abstraction\n\n",
              wt::kVersion);
  std::printf("usage: wholetone [--help] [--version] COMMAND [options]\n\ncommands:\n");
  for (const auto& c : wt::cli::commands())
    std::printf("  %-12s %s\n", c.name.c_str(), c.summary.c_str());
  std::printf("\nRun 'wholetone COMMAND --help' for the options of a command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printUsage();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::printf("wholetone %s\n", wt::kVersion);
    return 0;
  }
  for (const auto& cmd : wt::cli::commands()) {
    if (cmd.name != args[0]) continue;
    std::vector<std::string> rest(args.begin() + 1, args.end());
    for (const auto& a : rest)
      if (a == "--help" || a == "-h") {
        std::printf("%s", wt::cli::commandHelp(cmd).c_str());
        return 0;
      }
    wt::cli::Args parsed;
    wt::Status s = wt::cli::parseArgs(cmd, rest, parsed);
    if (s) s = cmd.run(parsed);
    if (!s) {
      std::fprintf(stderr, "wholetone: %s\n", s.message().c_str());
      return 2;
    }
    return 0;
  }
  std::fprintf(stderr, "wholetone: unknown command '%s' (see wholetone --help)\n", args[0].c_str());
  return 2;
}
