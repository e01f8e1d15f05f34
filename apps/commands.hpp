#pragma once
// Each subcommand registers itself on the top-level CLI11 app and returns a runner.
#include <cstdio>
#include <CLI/CLI.hpp>
#include <string>

#include "solver/case.hpp"
#include "solver/grid.hpp"
#include <functional>
#include <vector>

namespace liftoff::app {

using Runner = std::function<int()>;
struct Command {
  CLI::App* sub = nullptr;
  Runner run;
};

/// --nx/--ny of the commands: a new size on an axis makes that axis uniform (the case's grid
/// sections refer to node indices of the original size); the other axis is kept. The result is
/// checked against the machine's memory.
inline void override_grid(Case& c, int nx, int ny) {
  GridSpec& spec = c.numerics.grid;
  if (nx > 0 && nx != spec.nx) spec.nx = nx, spec.x_sections.clear();
  if (ny > 0 && ny != spec.ny) spec.ny = ny, spec.y_sections.clear();
  check_grid_memory(c.source_file, spec.nx, spec.ny);
}

/// tov, takeoff and sweep run on the case's grid: say so when the case asks for adaptation.
inline void note_grid_not_adapted(const Case& c, const char* command) {
  if (c.numerics.grid.adapt != 0)
    std::printf("note: numerics.grid.adapt (CML's iadpt) is honoured by liftoff fly only; liftoff %s runs "
                "on the case's %s grid, since the pressure it would adapt to changes with the disk speed\n",
                command,
                c.numerics.grid.x_sections.empty() && c.numerics.grid.y_sections.empty() ? "uniform" : "graded");
}

// add_*: one per subcommand file in apps/ (apps/cmd_NAME.cpp defines add_NAME).
// Each registers its CLI11 subcommand on `app` and returns the runner to call when it was parsed.
Command add_convert(CLI::App& app);
Command add_geometry(CLI::App& app);
Command add_fly(CLI::App& app);
Command add_tov(CLI::App& app);
Command add_render(CLI::App& app);
Command add_takeoff(CLI::App& app);      // apps/cmd_takeoff.cpp: the take-off run (main job)
Command add_sweep(CLI::App& app);        // apps/cmd_sweep.cpp: sweep and Monte Carlo studies
Command add_sweep_point(CLI::App& app);  // apps/cmd_sweep.cpp: hidden, one point (worker process)
}  // namespace liftoff::app
