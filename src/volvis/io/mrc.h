// MRC / CCP4 maps (.mrc, .map, .ccp4, .mrcs), the density maps of cryo-EM and
// crystallography: a 1024-byte header of 32-bit words, an extended header of NSYMBT bytes
// (skipped), then the voxels, columns fastest.
//
// Read: modes 0 (int8; uint8 where an IMOD header flags its bytes unsigned), 1 (int16),
// 2 (float32) and 6 (uint16); int8 becomes float32, as NIfTI's other types do. Either
// byte order, by the machine stamp (by the mode's plausibility where the stamp is
// unset). MAPC/MAPR/MAPS give which of x, y, z the columns, rows and sections run along;
// the voxels are reordered to x fastest. The spacing is the cell length over the
// sampling (CELLA / MX, ...) in Ångström, 1 where either is 0. The origin (ORIGIN, or
// NXSTART times the spacing) is not kept: a Volume has none. The data must be exactly
// NX*NY*NZ values long; stacks (.mrcs) read as a volume of NZ sections.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True for "MAP " at byte 208 (MRC2014 and CCP4).
bool sniff_mrc(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_mrc(const std::string& path, const ReadOptions& options,
                FileList* files = nullptr);

}  // namespace volvis::io
