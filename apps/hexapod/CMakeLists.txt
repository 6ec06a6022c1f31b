# apps/hexapod — the closed loop as a library (ganglion_hexapod_app, so tests and benches link it) and the
# ganglion-hexapod program.
add_library(ganglion_hexapod_app
  hexapod_bodies.cc
  hexapod_camera_view.cc
  hexapod_cli.cc
  hexapod_dashboard.cc
  hexapod_loop.cc
  hexapod_run_folder.cc
  hexapod_service_notify.cc
  hexapod_summary.cc
  hexapod_sweep.cc
)
add_library(ganglion::hexapod_app ALIAS ganglion_hexapod_app)
target_link_libraries(ganglion_hexapod_app PUBLIC ganglion::kernels ganglion::circuit ganglion::devices_sim ganglion::runtime ganglion::cli
  ganglion::dashboard PRIVATE ganglion_warnings)
ganglion_shipped_data(plots.py ${CMAKE_CURRENT_SOURCE_DIR}/plots.py PROGRAM)
target_compile_definitions(ganglion_hexapod_app PRIVATE
  GANGLION_VERSION="${PROJECT_VERSION}")
# Circuit groups that include a NIR graph (`graph: FILE.nir`, --circuit) when the build has NIR (HDF5).
if(TARGET ganglion::nir)
  target_link_libraries(ganglion_hexapod_app PRIVATE ganglion::nir)
  target_compile_definitions(ganglion_hexapod_app PRIVATE GANGLION_HAVE_NIR=1)
endif()
# The MuJoCo bodies (--body mujoco, mujoco-fast; walk --gait; --record/--frames) when the build has them.
if(TARGET ganglion::devices_mujoco)
  target_link_libraries(ganglion_hexapod_app PRIVATE ganglion::devices_mujoco)
  target_compile_definitions(ganglion_hexapod_app PRIVATE GANGLION_HAVE_MUJOCO=1)
else()
  ganglion_left_out("ganglion-hexapod --body mujoco (no MuJoCo target)")
endif()

# ---- the robot body (--body robot, probe, servo, --fake-bus; robot_*.cc, safe_stop.cc) when the build has it
if(TARGET ganglion::devices_robot)
  target_sources(ganglion_hexapod_app PRIVATE robot_config.cc robot_commands.cc robot_run.cc safe_stop.cc)
  # GCC 12's false positive inside Boost.Asio's epoll reactor, as for devices/gpio.cc.
  set_source_files_properties(safe_stop.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
  target_link_libraries(ganglion_hexapod_app PUBLIC ganglion::devices_robot)
  target_compile_definitions(ganglion_hexapod_app PUBLIC GANGLION_HAVE_ROBOT=1)
  # The component "system": the robot's configs in /etc/ganglion and the systemd unit. Absolute on purpose (the
  # unit and docs/hardware.md name /etc/ganglion/robot.yaml whatever the prefix), so it is left out of a plain
  # `cmake --install BUILD --prefix P` (which writes nothing outside P) and installed only when asked for,
  # `cmake --install BUILD --component system` (under DESTDIR when set), and by the package.
  set(GANGLION_INSTALL_CONFDIR /etc/ganglion CACHE PATH "where the robot's default configs are installed")
  set(GANGLION_INSTALL_SYSTEMD_UNITDIR /lib/systemd/system CACHE PATH "where ganglion-hexapod.service goes")
  install(FILES config/robot.yaml ${PROJECT_SOURCE_DIR}/devices/config/raspclaws_calibration.yaml
          DESTINATION ${GANGLION_INSTALL_CONFDIR} COMPONENT system EXCLUDE_FROM_ALL)
  # The unit is installed, never enabled: the package's postinst only creates the service user.
  install(FILES config/ganglion-hexapod.service DESTINATION ${GANGLION_INSTALL_SYSTEMD_UNITDIR}
          COMPONENT system EXCLUDE_FROM_ALL)
  install(FILES ${PROJECT_SOURCE_DIR}/docs/hardware.md ${PROJECT_SOURCE_DIR}/docs/hexapod.md
          DESTINATION ${CMAKE_INSTALL_DOCDIR})
else()
  target_compile_definitions(ganglion_hexapod_app PUBLIC GANGLION_HAVE_ROBOT=0)
  ganglion_left_out("ganglion-hexapod --body robot, probe, servo (no robot body target)")
endif()
# ---- end robot body

add_executable(ganglion-hexapod main.cc)
target_link_libraries(ganglion-hexapod PRIVATE ganglion_hexapod_app ganglion::mpi ganglion_warnings)
set_target_properties(ganglion-hexapod PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
install(TARGETS ganglion-hexapod RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The man page from --help-all: the program's help and every command's flags.
if(GANGLION_MAN_PAGES)
  ganglion_host_command(ganglion-hexapod hexapod_man_command)
  ganglion_help2man_page(ganglion-hexapod
    "learn a tripod gait with a spiking central pattern generator, in simulation or on a RaspClaws hexapod"
    ganglion-hexapod --help-option=--help-all "${hexapod_man_command}")
endif()

if(GANGLION_BUILD_TESTS)
  # plots.py on a real run folder and sweep folder: every figure is written and not blank.
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  ganglion_host_command(ganglion-hexapod hexapod_command)
  add_test(NAME hexapod_plots.draws_run_and_sweep_folders
           COMMAND ${GANGLION_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/plot/hexapod_plots_test.py ${hexapod_command}
                   ${CMAKE_CURRENT_SOURCE_DIR}/plots.py ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
  set_tests_properties(hexapod_plots.draws_run_and_sweep_folders PROPERTIES LABELS "apps;plots" ENVIRONMENT MPLBACKEND=Agg)
endif()
