# One folder per program, as in app/: isolab-cli is always built, the desktop application and
# isolab-view with ISOLAB_BUILD_APP.
add_subdirectory(isolab-cli)
if(ISOLAB_BUILD_APP)
  add_subdirectory(isolab)
  add_subdirectory(isolab-view)
endif()
