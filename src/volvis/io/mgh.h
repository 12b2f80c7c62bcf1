// FreeSurfer MGH volumes (.mgh) and their gzip-compressed form (.mgz): a big-endian
// header of 284 bytes (version 1, width, height, depth, frames, type, dof, the RAS flag,
// voxel sizes, direction cosines and centre), then the voxels, width fastest, frame after
// frame, then optional tags.
//
// Read: types 0 (uchar), 1 (int, 32-bit), 3 (float) and 4 (short); int becomes float32,
// as NIfTI's other types do. The first frame of a multi-frame file is read, with a note
// on stderr. The spacing is the header's voxel size where the RAS flag is set, else 1.
// vox2ras (the direction cosines and centre) is not kept: a Volume has no orientation,
// and the voxels stay in file order. Recognised by extension; a file ending in .mgh may
// be gzip-compressed too.
#pragma once

#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

Volume read_mgh(const std::string& path, const ReadOptions& options,
                FileList* files = nullptr);

}  // namespace volvis::io
