// The NIfTI-1 writer: a single-file .nii (or .nii.gz) with the volume's orientation as
// both sform and qform.
#include <nifti2_io.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "volvis/io/gzip.h"
#include "volvis/io/nifti.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

// The header is written in the machine's byte order (readers tell it by sizeof_hdr), and
// the voxels with it.
static_assert(std::endian::native == std::endian::little,
              "NIfTI headers are written as little-endian structs");

static_assert(sizeof(nifti_1_header) == 348);

// The 348-byte header, the 4-byte extension flag (no extensions), then the voxels.
constexpr int kVoxelOffset = 352;

struct NiftiType {
    short datatype, bitpix;
};

NiftiType nifti_type(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return {DT_UINT8, 8};
        case VoxelType::UInt16:
            return {DT_UINT16, 16};
        case VoxelType::Int16:
            return {DT_INT16, 16};
        case VoxelType::Float32:
            break;
    }
    return {DT_FLOAT32, 32};
}

// The sform and qform of a volume in a patient's frame: NIfTI's RAS, from LPS. The qform
// is the closest rotation (and qfac flip) to the axes; it equals the sform where the
// axes are orthonormal, as they are in every scanner's file.
void set_transforms(nifti_1_header& h, const Orientation& o, Vec3f spacing) {
    nifti_dmat44 affine{};
    for (int a = 0; a < 3; ++a) {
        Vec3d column = flip_lps_ras(o.axes[std::size_t(a)]) * double(spacing[a]);
        for (int r = 0; r < 3; ++r) affine.m[r][a] = column[r];
    }
    Vec3d origin = flip_lps_ras(o.origin);
    for (int r = 0; r < 3; ++r) affine.m[r][3] = origin[r];
    affine.m[3][3] = 1.0;
    float* rows[3] = {h.srow_x, h.srow_y, h.srow_z};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) rows[r][c] = float(affine.m[r][c]);
    double qb, qc, qd, qx, qy, qz, dx, dy, dz, qfac;
    nifti_dmat44_to_quatern(affine, &qb, &qc, &qd, &qx, &qy, &qz, &dx, &dy, &dz, &qfac);
    h.quatern_b = float(qb), h.quatern_c = float(qc), h.quatern_d = float(qd);
    h.qoffset_x = float(qx), h.qoffset_y = float(qy), h.qoffset_z = float(qz);
    h.pixdim[0] = float(qfac);
    // Scanner-based anatomical coordinates: what DICOM's patient frame is.
    h.sform_code = h.qform_code = NIFTI_XFORM_SCANNER_ANAT;
}

nifti_1_header header_of(const Volume& volume, const std::string& path) {
    nifti_1_header h{};
    h.sizeof_hdr = 348;
    h.regular = 'r';
    Vec3i d = volume.dims();
    for (int extent : {d.x, d.y, d.z})
        if (extent > std::numeric_limits<short>::max())
            throw Error(path,
                        str_cat("NIfTI-1 holds at most 32767 voxels along an axis, ",
                                "the volume is ", d.x, " x ", d.y, " x ", d.z));
    const short dim[8] = {3, short(d.x), short(d.y), short(d.z), 1, 1, 1, 1};
    std::copy(std::begin(dim), std::end(dim), h.dim);
    NiftiType type = nifti_type(volume.type());
    h.datatype = type.datatype;
    h.bitpix = type.bitpix;
    Vec3f s = volume.spacing();
    const float pixdim[8] = {1.f, s.x, s.y, s.z, 1.f, 1.f, 1.f, 1.f};
    std::copy(std::begin(pixdim), std::end(pixdim), h.pixdim);
    h.vox_offset = float(kVoxelOffset);
    h.scl_slope = 1.f;
    h.xyzt_units = NIFTI_UNITS_MM;
    std::strncpy(h.descrip, "Written by VolVis", sizeof h.descrip - 1);
    // A frame without anatomy (NRRD's scanner-xyz) is no NIfTI space: its files keep
    // codes 0, the voxels laid out by pixdim alone.
    if (volume.has_patient_coordinates()) set_transforms(h, *volume.orientation(), s);
    std::memcpy(h.magic, "n+1", 4);
    return h;
}

// Compressed by name (.nii.gz) alone, as the NIfTI library tells them apart.
bool is_gzip_path(const std::string& path, const WriteOptions& options) {
    return writes_format(path, options, ".nii.gz");
}

}  // namespace

void write_nifti(const Volume& volume, const std::string& path,
                 const WriteOptions& options) {
    nifti_output_files(path, options);  // refuses the names it does not write
    const nifti_1_header header = header_of(volume, path);
    auto write = [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(&header), sizeof header);
        const char no_extensions[4] = {0, 0, 0, 0};
        out.write(no_extensions, sizeof no_extensions);
        write_voxels(out, volume, ByteOrder::Little);
    };
    AtomicFile file(path);
    if (is_gzip_path(path, options))
        write_deflated(file.stream(), Container::Gzip, write);
    else
        write(file.stream());
    file.commit();
}

FileList nifti_output_files(const std::string& path, const WriteOptions& options) {
    if (!writes_format(path, options, ".nii") && !is_gzip_path(path, options))
        throw Error(path,
                    "NIfTI is written as one .nii or .nii.gz file, not as a "
                    ".hdr/.img pair");
    return {path};
}

}  // namespace volvis::io
