# dartcatch_ui: the operator application's widgets (docs/operator-app.md). Qt 6 Widgets, core-profile
# OpenGL (with a QPainter fallback) and Qt Charts. Reads engine snapshots; computes no physics.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts)

file(GLOB _ui_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB _ui_hdr CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
add_library(dartcatch_ui STATIC ${_ui_src} ${_ui_hdr})
set_target_properties(dartcatch_ui PROPERTIES AUTOMOC ON)
target_include_directories(dartcatch_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dartcatch_ui PUBLIC dartcatch::engine Qt6::Widgets Qt6::OpenGL
                      Qt6::OpenGLWidgets Qt6::Charts PRIVATE dartcatch_warnings)
