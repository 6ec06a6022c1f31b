# ganglion::kernels — neuron models, input generators, learning and reward rules, ready-made circuits.
add_library(ganglion_kernels
  builtin_registry.cc
  cuba_lif.cc
  cuba_network.cc
  hexapod_convergence.cc
  hexapod_cpg.cc
  hexapod_reward.cc
  hexapod_rules.cc
  loihi_lif.cc
  nir_neuron.cc
  paper_lif.cc
  sources.cc
  stdp.cc
)
add_library(ganglion::kernels ALIAS ganglion_kernels)
target_link_libraries(ganglion_kernels PUBLIC ganglion::runtime PRIVATE $<BUILD_INTERFACE:ganglion_warnings>)
set_target_properties(ganglion_kernels PROPERTIES OUTPUT_NAME ganglion-kernels EXPORT_NAME kernels)
# cuba_lif.cc: the CUBA batch update vectorises only if the compiler may evaluate both sides of its
# selects, which needs -fno-trapping-math (no effect on values; no FP-exception flags are read).
# -ffp-contract=off keeps FMA contraction out, so its AVX2/AVX-512 clones, the scalar update and
# aarch64 builds all round identically.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cuba_lif.cc PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math;-ffp-contract=off>")
# nir_neuron.cc: no FMA contraction either, so its Euler steps round as NIR's numpy reference does, on
# every target (aarch64 compilers contract by default).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/nir_neuron.cc PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
add_subdirectory(circuit)
add_subdirectory(nir)
