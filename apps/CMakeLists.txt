# One executable, `liftoff`, with a subcommand per file; main.cpp only wires them together.
add_executable(liftoff_cli
  main.cpp
  cmd_geometry.cpp
  cmd_convert.cpp
  cmd_fly.cpp
  cmd_tov.cpp
  cmd_render.cpp
  cmd_takeoff.cpp
  cmd_sweep.cpp
)
set_target_properties(liftoff_cli PROPERTIES OUTPUT_NAME liftoff)
target_link_libraries(liftoff_cli PRIVATE liftoff::liftoff CLI11::CLI11)
