// The six integrators, one per render mode, each in its own file: they trace every
// pixel of `image` for `frame` with the frame's filter and voxel type.
#pragma once

#include "volvis/render/frame.h"
#include "volvis/render/image.h"
#include "volvis/volume/volume.h"

namespace volvis {

void render_slicer(const Frame& frame, const Volume& volume, Image& image,
                   const RenderOptions& options, RenderStats& stats);
void render_mip(const Frame& frame, const Volume& volume, Image& image,
                const RenderOptions& options, RenderStats& stats);
void render_composite(const Frame& frame, const Volume& volume, Image& image,
                      const RenderOptions& options, RenderStats& stats);
void render_isosurface(const Frame& frame, const Volume& volume, Image& image,
                       const RenderOptions& options, RenderStats& stats);
// Path tracing writes each pixel's sums over the frame's samples (Frame::first_sample).
void render_path_trace(const Frame& frame, const Volume& volume, Image& sums,
                       const RenderOptions& options, RenderStats& stats);
void render_transfer_function_2d(const Frame& frame, const Volume& volume, Image& image,
                                 const RenderOptions& options, RenderStats& stats);

}  // namespace volvis
