# ganglion::circuit — circuit files (YAML, ganglion-circuit/1), the plug-in loader.
add_library(ganglion_circuit circuit.cc document.cc plugin_loader.cc run_folder.cc session.cc)
add_library(ganglion::circuit ALIAS ganglion_circuit)
target_link_libraries(ganglion_circuit PUBLIC ganglion::kernels ganglion::runtime PRIVATE ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:ganglion_warnings>)
set_target_properties(ganglion_circuit PROPERTIES OUTPUT_NAME ganglion-circuit EXPORT_NAME circuit)
