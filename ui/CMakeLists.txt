# ui: front ends. cli/ is the `sketch2face` binary, a thin layer over engine/;
# desktop/ is its `ui` subcommand (GLFW, OpenGL 3.3 core, Dear ImGui).

# The desktop app builds when its Debian packages are there (scripts/setup.sh);
# without them `sketch2face ui` says the build has no GUI.
find_package(glfw3 3.3 QUIET)
find_package(OpenGL QUIET COMPONENTS OpenGL)
find_path(S2F_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui)
find_library(S2F_IMGUI_LIB imgui)
find_path(S2F_GLM_INCLUDE glm/glm.hpp)
find_library(S2F_STB_LIB stb)
set(S2F_GUI_FOUND OFF)
if(glfw3_FOUND AND TARGET OpenGL::OpenGL AND S2F_IMGUI_INCLUDE AND S2F_IMGUI_LIB AND S2F_GLM_INCLUDE)
  set(S2F_GUI_FOUND ON)
endif()
option(S2F_GUI "Build the desktop app (sketch2face ui)" ${S2F_GUI_FOUND})
if(S2F_GUI AND NOT S2F_GUI_FOUND)
  message(FATAL_ERROR "S2F_GUI needs libglfw3-dev, libglm-dev, libimgui-dev and OpenGL (scripts/setup.sh)")
endif()

if(S2F_GUI)
  # Dear ImGui as Debian ships it: a static library with the backends in it
  # (only the OpenGL 3 renderer is used; the window's input goes through the
  # app's own event queue, not the GLFW backend).
  add_library(s2f_imgui INTERFACE)
  target_include_directories(s2f_imgui INTERFACE ${S2F_IMGUI_INCLUDE} ${S2F_IMGUI_INCLUDE}/backends)
  target_link_libraries(s2f_imgui INTERFACE ${S2F_IMGUI_LIB} ${CMAKE_DL_LIBS})
  if(S2F_STB_LIB)
    target_link_libraries(s2f_imgui INTERFACE ${S2F_STB_LIB})
  endif()
  # The app's logic: no GL, no window (the tests link this with a mock renderer).
  add_library(s2f_desktop_core STATIC
    desktop/events.cpp desktop/tools.cpp desktop/shortcuts.cpp desktop/session_worker.cpp
    desktop/camera.cpp desktop/app.cpp desktop/app_draw.cpp desktop/pen_pressure.cpp)
  target_link_libraries(s2f_desktop_core PUBLIC s2f_engine s2f_imgui nlohmann_json::nlohmann_json Threads::Threads)
  target_include_directories(s2f_desktop_core PUBLIC ${CMAKE_SOURCE_DIR})
  # The window and the GL renderer.
  add_library(s2f_desktop STATIC desktop/window.cpp desktop/renderer_gl.cpp desktop/pen_pressure_x11.cpp)
  target_include_directories(s2f_desktop PRIVATE ${S2F_GLM_INCLUDE})
  target_link_libraries(s2f_desktop PUBLIC s2f_desktop_core glfw OpenGL::OpenGL)
  # Pen pressure (GLFW 3.3 has none): XInput 2 on X11, where libXi is found
  # (libxi-dev); without it the app builds and reports no pressure.
  find_package(X11 QUIET)
  if(X11_FOUND AND X11_Xi_FOUND)
    target_link_libraries(s2f_desktop PRIVATE X11::X11 X11::Xi)
    target_compile_definitions(s2f_desktop PRIVATE S2F_HAVE_XI=1)
    message(STATUS "sketch2face ui: pen pressure through XInput 2 (libXi)")
  else()
    target_compile_definitions(s2f_desktop PRIVATE S2F_HAVE_XI=0)
    message(STATUS "sketch2face ui: no libXi (libxi-dev): the app reports no pen pressure")
  endif()
endif()

file(GLOB S2F_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(sketch2face ${S2F_CLI_SOURCES})
target_link_libraries(sketch2face PRIVATE s2f_offline s2f_bench)
if(S2F_GUI)
  target_link_libraries(sketch2face PRIVATE s2f_desktop)
  target_compile_definitions(sketch2face PRIVATE S2F_HAVE_GUI=1)
else()
  target_compile_definitions(sketch2face PRIVATE S2F_HAVE_GUI=0)
endif()
set_target_properties(sketch2face PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
