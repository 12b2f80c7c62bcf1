// BigDataViewer's XML (SpimData, as Fiji's BigDataViewer and BigStitcher write it): the
// file beside a BigDataViewer .h5 that says which HDF5 file holds the voxels and how
// large a voxel is, which the .h5 itself does not:
//
//   <SpimData version="0.2">
//     <BasePath type="relative">.</BasePath>
//     <SequenceDescription>
//       <ImageLoader format="bdv.hdf5"><hdf5 type="relative">cells.h5</hdf5></ImageLoader>
//       <ViewSetups>
//         <ViewSetup><id>0</id><size>640 480 120</size>
//           <voxelSize><unit>micrometer</unit><size>0.5 0.5 2.0</size></voxelSize>
//         </ViewSetup>
//       </ViewSetups>
//     </SequenceDescription>
//     <ViewRegistrations>...</ViewRegistrations>
//   </SpimData>
//
// Sizes are x y z (the .h5's datasets are z y x). Relative paths are relative to the
// base path, itself relative to the XML's folder. Only the voxel size is read: the view
// registrations (affines that place the views in a shared space) are not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/io/volume_io.h"

namespace volvis::io {

struct BdvSetup {
    int id = 0;
    std::optional<Vec3f> voxel_size;  // x, y, z; nullopt where the setup gives none
};

struct BdvXml {
    std::string hdf5_file;  // the ImageLoader's file, resolved against the XML's folder
    std::vector<BdvSetup> setups;  // in the order of the XML, at least one
};

// Parses the text of the XML file `path` (which relative paths are resolved against).
// Throws a one-line Error naming `path` for malformed XML, an image loader other than
// bdv.hdf5, no view setup, or a voxel size that is not three positive numbers.
BdvXml parse_bdv_xml(std::string_view text, const std::string& path);

// Reads and parses the XML file `path`, appending it to `files` unless that is null.
BdvXml read_bdv_xml_file(const std::string& path, FileList* files = nullptr);

// The XML beside a BigDataViewer .h5: the same stem with .xml, where it exists and names
// that .h5 as its image loader's file; nullopt otherwise. Throws Error as
// read_bdv_xml_file() does for a companion that is malformed.
std::optional<BdvXml> companion_bdv_xml(const std::string& hdf5_file, FileList* files);

// The view setup whose full resolution the HDF5 dataset `dataset` is
// ("/t00000/s01/0/cells": 1), or nullopt for any other dataset.
std::optional<int> bdv_full_resolution_setup(const std::string& dataset);

// The voxel size of setup `setup`, or nullopt where the XML has no such setup or it gives
// none.
std::optional<Vec3f> bdv_voxel_size(const BdvXml& xml, int setup);

// Table entries (formats.cpp): "<SpimData" in the first bytes of the file, and the full
// resolution of the first view setup at time point 0 (/t00000/sNN/0/cells) of the HDF5
// file it names, with its voxel size.
bool sniff_bdv_xml(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_bdv_xml(const std::string& path, const ReadOptions& options,
                    FileList* files = nullptr);

}  // namespace volvis::io
