// The JSON form of a Scene, for scene files, the command line's --tf files and the
// viewer.
//
// A scene file is one object; every key is optional and a missing key keeps the value of
// the `defaults` passed in, so a file may set only what it changes:
//
//   {"mode": "iso", "view": {"elevation": 20, "zoom": 1.5}, "iso": {"value": 0.3},
//    "shading": {"model": "gooch", "boundary": {"enabled": true}}}
//
// The keys, what each accepts and its default are in the table of scene_parameters.cpp
// (the key "sampling.step" is "step" in the object "sampling"); `volvis render --help`
// lists them all, as scene_parameter_listing() writes them. --dump-scene writes every key.
//
// Colours are arrays of numbers in [0, 1]; every number must be finite. A transfer
// function is an array of points (at least 2, distinct values; [] is the unset function
// that the renderer fills from a preset) or an object {"points": [...]}; each point needs
// "value" and "color". A 2D function is an array of widgets (or {"widgets": [...]}); a
// widget needs "base", its other keys default as in TriangleWidget (their ranges are in the
// same table), and gradient_min <= gradient_max. Unknown keys, wrong types and values out of range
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
