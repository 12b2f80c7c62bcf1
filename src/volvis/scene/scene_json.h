// The JSON form of a Scene, for scene files, the command line's --tf files and the
// viewer.
//
// A scene file is one object; every key is optional and a missing key keeps the value of
// the `defaults` passed in, so a file may set only what it changes:
//
//   {
//     "mode": "composite",                    slicer | mip | composite | iso | tf2d
//     "view": {
//       "projection": "orthographic",         orthographic | perspective
//       "azimuth": 0, "roll": 0,              degrees
//       "elevation": 0,                       degrees, [-90, 90]
//       "zoom": 1,                            (0, 1000]
//       "field_of_view": 30,                  (0, 180), perspective only
//       "look_at": null                       or {"eye": [x,y,z], "target": [x,y,z],
//     },                                          "up": [x,y,z]}, up defaults to +z
//     "sampling": {
//       "interpolation": "linear",            nearest | linear | cubic
//       "cubic_a": -0.75,                     [-1, 0]
//       "cubic_gradient": false,
//       "step": 1,                            (0, 100]
//       "jitter": false,
//       "early_termination": 0.95             (0, 1]
//     },
//     "slicer": {"use_transfer_function": false},
//     "mip": {"use_transfer_function": false},
//     "transfer_function": [{"value": 95, "color": [r, g, b, a]}, ...],
//     "transfer_function_2d": [{"base": 150, "radius": 20, "gradient_min": 0,
//                               "gradient_max": 1e30, "color": [r, g, b], "opacity": 1}],
//     "iso": {"value": null,                  null: the middle of the range
//             "color": [r, g, b],
//             "tolerance": 0.01},             (0, 1]
//     "shading": {
//       "model": "phong",                     none | phong | gooch
//       "phong": {"ka": 0.1, "kd": 0.7, "ks": 0.2,     each in [0, 1]
//                 "shininess": 100},                   [0, 10000]
//       "gooch": {"b": 0.4, "y": 0.4, "alpha": 0.2, "beta": 0.6},   each in [0, 1]
//       "boundary": {"enabled": false, "k_gc": 0, "k_gs": 1, "k_ge": 1},
//       "silhouette": {"enabled": false, "k_sc": 0, "k_ss": 1, "k_se": 1}
//     },                                      factors k_?c, k_?s in [0, 10],
//                                             exponents k_?e in [0, 100]
//     "image": {"width": 0, "height": 0,      both 0 (automatic) or both 1..16384
//               "background": [r, g, b, a]}
//   }
//
// Colours are arrays of numbers in [0, 1]; every number must be finite. A transfer
// function is an array of points (at least 2, distinct values; [] is the unset function
// that the renderer fills from a preset) or an object {"points": [...]}; each point needs
// "value" and "color". A 2D function is an array of widgets (or {"widgets": [...]}); a
// widget needs "base", its other keys default as in TriangleWidget, with radius > 0 and
// 0 <= gradient_min <= gradient_max. Unknown keys, wrong types and values out of range
// throw Error naming the JSON path, e.g. "shading.phong.ks: must be within [0, 1]" or
// "transfer_function[2].color: expected 4 numbers". Files may contain // and /* */
// comments.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "volvis/scene/scene.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"

namespace volvis {

// Every field, enums by name, unset optionals as null.
nlohmann::json scene_to_json(const Scene& scene);
// Keys present override `defaults`; throws Error "<json path>: <problem>".
Scene scene_from_json(const nlohmann::json& json, const Scene& defaults = {});

// Errors are one line, "<path>: <json path>: <problem>", also for a missing file and a
// JSON syntax error (with nlohmann's line and column).
Scene read_scene_file(const std::string& path, const Scene& defaults = {});
// Written through AtomicFile, pretty-printed; throws Error on failure.
void write_scene_file(const Scene& scene, const std::string& path);

// The transfer functions alone. `json_path` prefixes the error messages ("" for none).
nlohmann::json transfer_function_to_json(
    const TransferFunction1D& tf);  // array of points
nlohmann::json transfer_function_to_json(
    const TransferFunction2D& tf);  // array of widgets
TransferFunction1D transfer_function_from_json(const nlohmann::json& json,
                                               std::string_view json_path);
TransferFunction2D transfer_function_2d_from_json(const nlohmann::json& json,
                                                  std::string_view json_path);

// A file holding a 1D transfer function in either form above; unlike in a scene, an empty
// function is an error. Errors as for read_scene_file.
TransferFunction1D read_transfer_function_file(const std::string& path);
void write_transfer_function_file(const TransferFunction1D& tf, const std::string& path);

}  // namespace volvis
