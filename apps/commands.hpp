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

// add_*: one per subcommand file in apps/.
}  // namespace liftoff::app
