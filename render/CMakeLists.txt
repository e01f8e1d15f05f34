# render/: pictures. PNG writing and colour maps are always built (libpng is required);
# the OSMesa renderer is optional. Keep the lists explicit (one line per file).
target_sources(liftoff PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/png.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/colormap.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/synthetic_run.cpp
)

if(LIFTOFF_HAVE_RENDER)
  # ---- OSMesa renderer (to be filled in): its sources and libraries go here, e.g.
  #   target_sources(liftoff PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/osmesa_context.cpp)
  #   target_link_libraries(liftoff PUBLIC PkgConfig::OSMESA)
  target_sources(liftoff PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/osmesa_context.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scene.cpp
  )
  target_link_libraries(liftoff PUBLIC PkgConfig::OSMESA)
endif()
