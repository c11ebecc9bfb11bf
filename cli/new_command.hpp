// new_command.hpp - `jibsim new FILE`: its options and how it hooks into the tool's
// command line (jibsim.cpp calls add_new_command before parsing and NewCommand::run
// after).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace jibsim::cli {

/// `jibsim new FILE [--force]`
struct NewOptions {
  std::string path;    ///< the scenario file to write
  bool force = false;  ///< --force: replace an existing FILE
};
int new_command(const NewOptions& options);

/// The `new` subcommand; the object must outlive app.parse().
struct NewCommand {
  CLI::App* app = nullptr;
  NewOptions options;
  bool parsed() const { return app && app->parsed(); }
  int run() const { return new_command(options); }
};
void add_new_command(CLI::App& app, NewCommand& command);

}  // namespace jibsim::cli
