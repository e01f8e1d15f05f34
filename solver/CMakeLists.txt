# solver/: the numerics and the host side. Keep the list explicit (one line per file).
target_sources(liftoff PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/grid.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry.cpp
)
