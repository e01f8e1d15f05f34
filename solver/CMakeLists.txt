# solver/: the numerics and the host side. Keep the list explicit (one line per file).
target_sources(liftoff PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/error.cpp
)
