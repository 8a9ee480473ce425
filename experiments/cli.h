#pragma once
// The `fieldtrack` command line as a function (main.cc): the executable calls it, and so does the
// Python module's `python3 -m fieldtrack`, in-process, after importing the user's modules.

namespace ft {

/// Parses argv and runs the subcommand; returns the exit status (0, 1 for a run-time error, 2 for
/// bad input), never calls exit(). Errors are printed to stderr.
int cliMain(int argc, char** argv);

}  // namespace ft
