# One folder per program:
#   isolab-cli/   headless, no Qt or VTK (always built)
#   isolab/       the Qt 5 + VTK 9 desktop application and its layer libraries
#   isolab-view/  the standalone GLFW + OpenGL viewer
add_subdirectory(isolab-cli)

if(ISOLAB_BUILD_APP)
  add_subdirectory(isolab)
  add_subdirectory(isolab-view)
endif()
