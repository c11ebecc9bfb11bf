// new_command.cpp - `jibsim new FILE`: write a commented scenario template for a crane
// of one's own (io::scenario_template), the paper's values as the example, named after
// the file. An existing FILE is kept unless --force is given (exit 3 naming it); the file
// is written atomically (io::write_file_atomically), so it is either complete or absent.
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "new_command.hpp"

#include "commands.hpp"
#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"

namespace jibsim::cli {

void add_new_command(CLI::App& app, NewCommand& command) {
  NewOptions& o = command.options;
  command.app = app.add_subcommand(
      "new",
      "Write a scenario file to start your own crane from: every key with its meaning,\n"
      "unit and plausible range, the paper's values as the example.");
  command.app->add_option("file", o.path, "The scenario file to write (TOML)")->option_text("FILE")->required();
  command.app->add_flag("--force", o.force, "Replace FILE if it exists");
}

int new_command(const NewOptions& o) {
  namespace fs = std::filesystem;

  // anything but a regular file (a link, even a dangling one or a loop, a device, a
  // directory) is never replaced; an existing file only with --force
  io::check_replaceable(o.path);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(o.path, ec)) && !o.force)
    throw InputError(o.path, "", "", "already exists; give --force to replace it");

  // the paper's case under the file's name
  Scenario example = load_scenario("", {});
  example.name = fs::path(o.path).stem().string();
  io::write_file_atomically(o.path, io::scenario_template(example));
  fmt::print("wrote {}: the paper's crane, every key with its meaning, unit and plausible range.\n"
             "Edit it for your crane, then: jibsim run {}\n",
             o.path, o.path);
  return kExitOk;
}

}  // namespace jibsim::cli
