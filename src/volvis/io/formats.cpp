// The table of volume formats. Each format lives in its own file and adds its entry here.
#include "volvis/io/bdv_xml.h"
#include "volvis/io/dicom.h"
#include "volvis/io/fld.h"
#include "volvis/io/hdf5.h"
#include "volvis/io/legacy_vtk.h"
#include "volvis/io/metaimage.h"
#include "volvis/io/mgh.h"
#include "volvis/io/mrc.h"
#include "volvis/io/nifti.h"
#include "volvis/io/nrrd.h"
#include "volvis/io/ome_zarr.h"
#include "volvis/io/raw.h"
#include "volvis/io/tiff.h"
#include "volvis/io/tuwien_dat.h"
#include "volvis/io/volume_io.h"
#include "volvis/io/voreen_dat.h"
#include "volvis/io/vti.h"

namespace volvis::io {

namespace {

bool keeps_any(const Orientation&) { return true; }
bool keeps_patient_frame(const Orientation& orientation) { return orientation.patient; }
bool keeps_translation(const Orientation& orientation) {
    return axis_aligned(orientation);
}

}  // namespace

std::span<const VolumeFormat> volume_formats() {
    static const std::vector<VolumeFormat> formats = {
        {"AVS field",
         {".fld"},
         sniff_fld,
         read_fld,
         write_fld,
         nullptr,
         fld_output_files},
        {"NRRD",
         {".nrrd", ".nhdr"},
         sniff_nrrd,
         read_nrrd,
         write_nrrd,
         nullptr,
         nrrd_output_files,
         keeps_any},
        {"MetaImage",
         {".mha", ".mhd"},
         sniff_metaimage,
         read_metaimage,
         write_metaimage,
         nullptr,
         metaimage_output_files,
         keeps_any},
        // A folder format: an OME-Zarr group or one of its levels, or a plain Zarr array.
        {"OME-Zarr",
         {".ome.zarr", ".zarr"},
         nullptr,
         read_ome_zarr,
         write_ome_zarr,
         sniff_zarr_folder,
         ome_zarr_output_files,
         keeps_translation},
        // DICOM and TIFF also read folders: a series, numbered single-page slices.
        {"DICOM series",
         {".dcm", ".dicom"},
         sniff_dicom,
         read_dicom,
         nullptr,
         sniff_dicom_folder},
        {"NIfTI",
         {".nii", ".nii.gz", ".hdr", ".img", ".hdr.gz", ".img.gz"},
         sniff_nifti,
         read_nifti,
         write_nifti,
         nullptr,
         nifti_output_files,
         keeps_patient_frame},
        {"TIFF stack",
         {".tif", ".tiff"},
         sniff_tiff,
         read_tiff,
         nullptr,
         sniff_tiff_folder},
        {"VTK XML image data",
         {".vti"},
         sniff_vti,
         read_vti,
         write_vti,
         nullptr,
         vti_output_files},
        {"legacy VTK",
         {".vtk"},
         sniff_legacy_vtk,
         read_legacy_vtk,
         write_legacy_vtk,
         nullptr,
         legacy_vtk_output_files},
        {"MRC/CCP4", {".mrc", ".mrcs", ".map", ".ccp4"}, sniff_mrc, read_mrc, nullptr},
        // MGH has no magic beyond a version word; .mgz is gzip.
        {"FreeSurfer MGH", {".mgh", ".mgz"}, nullptr, read_mgh, nullptr},
        // Also FILE:/DATASET, which format_of() gives this entry (is_hdf5_dataset_path).
        {"HDF5", {".h5", ".hdf5", ".he5", ".ims"}, sniff_hdf5, read_hdf5, nullptr},
        // The XML that names a BigDataViewer .h5 and its voxel size.
        {"BigDataViewer XML", {".xml"}, sniff_bdv_xml, read_bdv_xml, nullptr},
        // Keep these last, in this order. TU Wien .dat has no magic, only its exact size, so
        // every format with real magic is tried first; it also comes before the Voreen header
        // so that a .dat nobody recognised goes to its reader, whose messages fit both kinds.
        // Raw data has no magic at all and is read only with a layout given.
        {"TU Wien dat", {".dat"}, sniff_tuwien_dat, read_tuwien_dat, nullptr},
        {"Voreen header",
         {".dat"},
         sniff_voreen_dat,
         read_voreen_dat,
         write_voreen_dat,
         nullptr,
         voreen_dat_output_files},
        {"raw", {".raw"}, nullptr, read_raw, write_raw, nullptr, raw_output_files},
    };
    return formats;
}

}  // namespace volvis::io
