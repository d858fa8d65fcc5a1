// The subcommands of fieldcal-cli. Each returns the process exit code: 0 success,
// 1 bad input or failure (message on stderr), 2 usage error.
#pragma once

namespace fieldcal::cli {

int cmdFit(int argc, char** argv);
int cmdCorrect(int argc, char** argv);
int cmdEvaluate(int argc, char** argv);
int cmdCompare(int argc, char** argv);
int cmdSimulate(int argc, char** argv);
int cmdTrustmap(int argc, char** argv);
int cmdImport(int argc, char** argv);  // cmd_import.cpp
int cmdBake(int argc, char** argv);    // cmd_bake.cpp
int cmdServe(int argc, char** argv);   // serve/cmd_serve.cpp (links OpenIGTLink)

// argv[0] is the program, argv[1] the subcommand; options start at argv[2].
constexpr int kFirstOption = 2;

}  // namespace fieldcal::cli
