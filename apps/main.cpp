#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) { return sedonset::cli_main(argc, argv, std::cout, std::cerr); }
