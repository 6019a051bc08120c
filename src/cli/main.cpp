#include <iostream>

#include "cli/cli.h"

int main(int argc, char** argv) { return roughvib::cli::Run(argc, argv, std::cout, std::cerr); }
