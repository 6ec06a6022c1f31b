# ganglion::nir — NIR graph files (HDF5) into ganglion networks and back; .npy arrays. Needs the HDF5 C
# library (Debian libhdf5-dev); without it the NIR parts are left out.
# Debian ships hdf5.pc (the serial build); FindHDF5 would need the C language enabled.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GANGLION_HDF5 IMPORTED_TARGET hdf5)
endif()
if(NOT GANGLION_HDF5_FOUND)
  ganglion_left_out("NIR import/export (HDF5 C library not found: apt-get install libhdf5-dev)")
  return()
endif()
add_library(ganglion_nir hdf5_tree.cc graph.cc importer.cc exporter.cc npy.cc run_nir.cc circuit_graph.cc circuit_writer.cc
            provenance.cc)
add_library(ganglion::nir ALIAS ganglion_nir)
target_link_libraries(ganglion_nir PUBLIC ganglion::circuit ganglion::kernels ganglion::runtime
                      PRIVATE PkgConfig::GANGLION_HDF5 ganglion_warnings)
# run_nir.cc writes the version into config.json, as ganglion-run does for circuits.
set_source_files_properties(run_nir.cc PROPERTIES COMPILE_DEFINITIONS GANGLION_VERSION="${PROJECT_VERSION}")
set_target_properties(ganglion_nir PROPERTIES OUTPUT_NAME ganglion-nir EXPORT_NAME nir)
