// liftoff: contact take-off simulator of a hard-disk slider. Thin front end: parse options,
// initialise Kokkos, dispatch to the subcommand, turn exceptions into messages and exit codes.
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <iostream>

#include "apps/commands.hpp"
#include "kernels/types.hpp"
#include "liftoff_version.hpp"
#include "solver/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"liftoff: contact take-off simulator for hard-disk sliders"};
  app.set_version_flag("--version", std::string("liftoff ") + LIFTOFF_VERSION_STRING);
  app.require_subcommand(1);
  std::vector<liftoff::app::Command> commands;
  // (subcommands are registered here)
  commands.push_back(liftoff::app::add_geometry(app));
  commands.push_back(liftoff::app::add_convert(app));
  commands.push_back(liftoff::app::add_fly(app));
  commands.push_back(liftoff::app::add_tov(app));
  commands.push_back(liftoff::app::add_takeoff(app));
  commands.push_back(liftoff::app::add_render(app));
  commands.push_back(liftoff::app::add_sweep(app));
  commands.push_back(liftoff::app::add_sweep_point(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  int rc = 1;
  // The OpenMP runtime has already read its environment: with OMP_PROC_BIND unset it does not
  // bind threads, which is what "false" says. Setting it only silences Kokkos' advice banner.
  setenv("OMP_PROC_BIND", "false", /*overwrite=*/0);
  Kokkos::initialize(argc, argv);
  try {
    for (auto& c : commands)
      if (c.sub->parsed()) rc = c.run();
  } catch (const liftoff::InputError& e) {
    std::cerr << "liftoff: input error: " << e.what() << "\n";
    rc = 2;
  } catch (const std::exception& e) {
    std::cerr << "liftoff: error: " << e.what() << "\n";
    rc = 1;
  }
  Kokkos::finalize();
  return rc;
}
