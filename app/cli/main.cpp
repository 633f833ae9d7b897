#include <CLI/CLI.hpp>
#include <iostream>

#include "io/config.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dartcatch-cli: headless commands of the Dartcatch engine"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
