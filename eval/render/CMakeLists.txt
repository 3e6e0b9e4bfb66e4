# Figures (cooperrisk_render): an RGB raster with drawing primitives, a 5 x 7 bitmap font,
# the heatmap colour ramp, a PNG encoder (zlib deflate, or stored blocks) and the risk-map
# figure of the paper's Figure 3 and the demo's three-panel figure (perception, risk,
# planning). Pure library: no bus, no YAML, no logging.
find_package(ZLIB REQUIRED)
add_library(cooperrisk_render STATIC
  src/bitmap_font.cpp
  src/colormap.cpp
  src/figure3_panel.cpp
  src/figure_panel.cpp
  src/line_chart.cpp
  src/png.cpp
  src/raster.cpp
  src/risk_figure.cpp)
add_library(cooperrisk::render ALIAS cooperrisk_render)
target_include_directories(cooperrisk_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_render PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_render PUBLIC cooperrisk_msg cooperrisk_map
                      PRIVATE cooperrisk_risk ZLIB::ZLIB cooperrisk_warnings)
