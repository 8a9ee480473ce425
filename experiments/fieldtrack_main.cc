// The fieldtrack executable: the command line of experiments/main.cc.

#include "experiments/cli.h"

int main(int argc, char** argv) { return ft::cliMain(argc, argv); }
