# libFuzzer targets (built when VOLVIS_FUZZ is on, with clang): one per volume reader,
# one for numbered slice stacks, one for Zarr folders, one for the scene /
# transfer-function JSON, three for the HDF5 reader's own code, which the hdf5
# target reaches only in child processes, and one for BigDataViewer's XML
# (docs/robustness.md).
# fuzz/run.sh builds and runs them.
add_library(volvis_fuzz_support STATIC fuzz_input_file.cpp)
target_link_libraries(volvis_fuzz_support PUBLIC volvis_lib)
target_compile_options(volvis_fuzz_support PUBLIC -fsanitize=fuzzer-no-link)

function(volvis_add_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE volvis_fuzz_support)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(volvis_fuzzers fuzz_${name})
endfunction()

# One target per reader: NAME EXTENSION. Sniffing by magic bytes still comes first, as
# in `volvis`, so each target reaches the other readers too; its seeds steer it to its own.
set(VOLVIS_FUZZ_READERS
    fld .fld
    voreen_dat .dat
    tuwien_dat .dat
    nrrd .nrrd
    nrrd_detached .nhdr
    metaimage .mha
    metaimage_detached .mhd
    dicom .dcm
    nifti .nii
    tiff .tif
    vti .vti
    legacy_vtk .vtk
    mrc .mrc
    mgh .mgz
    hdf5 .h5)
add_custom_target(volvis_fuzzers)
while(VOLVIS_FUZZ_READERS)
  list(POP_FRONT VOLVIS_FUZZ_READERS name extension)
  volvis_add_fuzzer(${name} read_volume_fuzzer.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE VOLVIS_FUZZ_EXTENSION="${extension}")
endwhile()
volvis_add_fuzzer(slice_stack slice_stack_fuzzer.cpp)
volvis_add_fuzzer(zarr zarr_fuzzer.cpp)
volvis_add_fuzzer(scene_json scene_json_fuzzer.cpp)
volvis_add_fuzzer(hdf5_reply hdf5_reply_fuzzer.cpp)
volvis_add_fuzzer(hdf5_path hdf5_path_fuzzer.cpp)
volvis_add_fuzzer(hdf5_layout hdf5_layout_fuzzer.cpp)
volvis_add_fuzzer(bdv_xml bdv_xml_fuzzer.cpp)
# hdf5_layout.h names the library's types.
target_link_libraries(fuzz_hdf5_layout PRIVATE PkgConfig::HDF5)
target_link_libraries(fuzz_hdf5_path PRIVATE PkgConfig::HDF5)
