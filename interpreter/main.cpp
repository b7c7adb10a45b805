#include "interpreter/cli.hpp"

int main(int argc, char** argv) { return slp::run_cli(argc, argv); }
