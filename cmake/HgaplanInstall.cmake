# hgaplan_install_program(<target>): where an executable is installed. Inside the wheel it goes to
# the environment's bin/ (on PATH in a venv); otherwise to the usual bin directory.
function(hgaplan_install_program target)
  if(SKBUILD)
    install(TARGETS ${target} DESTINATION "${SKBUILD_SCRIPTS_DIR}")
  else()
    include(GNUInstallDirs)
    install(TARGETS ${target} DESTINATION "${CMAKE_INSTALL_BINDIR}")
  endif()
endfunction()
