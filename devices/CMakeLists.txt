# ganglion::devices — I2C buses, the PCA9685 and MPU-6050 drivers and register models, the RaspClaws servo
# array and step primitive, the IMU sampler and balance detector, GPIO. Knows the runtime only through
# event ingress (runtime/ingress.h). Optional parts are their own targets (camera/, sim/).
add_library(ganglion_devices
  attitude_estimator.cc
  balance_detector.cc
  body.cc
  event_port.cc
  faults.cc
  i2c_bus.cc
  imu_sampler.cc
  in_process_i2c_bus.cc
  linux_i2c_bus.cc
  mpu6050.cc
  mpu6050_model.cc
  pca9685.cc
  pca9685_model.cc
  servo_array.cc
  servo_calibration.cc
  step_sequencer.cc)
add_library(ganglion::devices ALIAS ganglion_devices)
target_include_directories(ganglion_devices PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ganglion>)
target_link_libraries(ganglion_devices
  PUBLIC ganglion::runtime Boost::headers Eigen3::Eigen Threads::Threads
  PRIVATE ganglion_warnings)
set_target_properties(ganglion_devices PROPERTIES OUTPUT_NAME ganglion-devices EXPORT_NAME devices)

# GPIO through libgpiod 1.6's C++ binding. Without it nothing GPIO is defined, and the build says so.
set(ganglion_have_gpiod OFF)
if(GANGLION_WITH_GPIOD)
  find_package(PkgConfig)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(GPIODCXX IMPORTED_TARGET libgpiodcxx)
  endif()
  if(GPIODCXX_FOUND)
    if(GPIODCXX_VERSION VERSION_GREATER_EQUAL 2)
      ganglion_left_out("GPIO (libgpiod ${GPIODCXX_VERSION} found; the 1.6 API is needed)")
    else()
      set(ganglion_have_gpiod ON)
    endif()
  else()
    ganglion_left_out("GPIO (libgpiod not found)")
  endif()
else()
  ganglion_left_out("GPIO (GANGLION_WITH_GPIOD=OFF)")
endif()
if(ganglion_have_gpiod)
  target_sources(ganglion_devices PRIVATE gpio.cc)
  # GCC 12 warns about a null dereference inside Boost.Asio's epoll reactor when it inlines it here
  # (boost/asio/detail/impl/scheduler.ipp, a false positive in a system header's code).
  set_source_files_properties(gpio.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
  target_link_libraries(ganglion_devices PUBLIC PkgConfig::GPIODCXX)
  target_compile_definitions(ganglion_devices PUBLIC GANGLION_HAVE_GPIOD=1)
else()
  target_compile_definitions(ganglion_devices PUBLIC GANGLION_HAVE_GPIOD=0)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/camera/CMakeLists.txt)
  add_subdirectory(camera)
endif()

# ---- ganglion::devices_robot — the `robot` body (robot_body.h) ---------------------------------------------
# The drivers above behind the body interface (body.h), with the camera's movement decision. It is the same
# code the Pi runs and the MuJoCo body reuses (devices/sim/mujoco links this target); it knows nothing of
# simulation. It needs the camera (OpenCV): without it the build leaves the robot body out and says so.
if(TARGET ganglion::devices_camera)
  add_library(ganglion_devices_robot robot_body.cc)
  add_library(ganglion::devices_robot ALIAS ganglion_devices_robot)
  target_include_directories(ganglion_devices_robot PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ganglion>)
  target_link_libraries(ganglion_devices_robot
    PUBLIC ganglion::devices ganglion::devices_camera ganglion::runtime
    PRIVATE ganglion_warnings)
  set_target_properties(ganglion_devices_robot PROPERTIES
    OUTPUT_NAME ganglion-devices-robot EXPORT_NAME devices_robot)
else()
  ganglion_left_out("robot body (needs the camera target, OpenCV)")
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
