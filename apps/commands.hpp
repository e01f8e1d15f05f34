#pragma once
// Each subcommand registers itself on the top-level CLI11 app and returns a runner.
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace liftoff::app {

using Runner = std::function<int()>;
struct Command {
  CLI::App* sub = nullptr;
  Runner run;
};

// add_*: one per subcommand file in apps/ (apps/cmd_NAME.cpp defines add_NAME).
// Each registers its CLI11 subcommand on `app` and returns the runner to call when it was parsed.
Command add_convert(CLI::App& app);
Command add_geometry(CLI::App& app);
Command add_fly(CLI::App& app);
Command add_tov(CLI::App& app);
Command add_render(CLI::App& app);
}  // namespace liftoff::app
