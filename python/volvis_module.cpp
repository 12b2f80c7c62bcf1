// volvis._volvis: the library for Python. Volumes wrap NumPy arrays without copying them
// and keep what the renderer derives from them between frames; scenes and transfer
// functions go through their JSON form, so that they are checked by the rules (and give
// the one-line messages) of scene files; render() takes the overrides of `volvis render`
// by the names of its flags. python/volvis/__init__.py adds the rest of the Python face.
#include <png.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <future>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "volvis/io/png.h"
#include "volvis/io/read_options_text.h"
#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/resolve_scene.h"
#include "volvis/scene/scene_json.h"
#include "volvis/scene/scene_overrides.h"
#include "volvis/scene/scene_parameters.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"
#include "volvis/util/error.h"
#include "volvis/volume/finite_voxels.h"
#include "volvis/volume/phantoms.h"
#include "volvis/volume/volume.h"

namespace py = pybind11;
using nlohmann::json;

namespace volvis::python {

namespace {

// ---- Python objects <-> JSON ----------------------------------------------------------

// `what` names the value in messages, e.g. "scene.view.azimuth".
json to_json(py::handle value, const std::string& what) {
    if (value.is_none()) return nullptr;
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (py::isinstance<py::int_>(value)) {
        try {
            return value.cast<std::int64_t>();
        } catch (const py::cast_error&) {
            throw Error(what, "integer out of range");
        }
    }
    if (py::isinstance<py::float_>(value)) return value.cast<double>();
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::dict>(value)) {
        json object = json::object();
        for (auto [key, item] : value.cast<py::dict>()) {
            if (!py::isinstance<py::str>(key))
                throw Error(what, str_cat("keys must be strings, not ",
                                          std::string(py::str(py::type::of(key)))));
            std::string name = key.cast<std::string>();
            object[name] = to_json(item, what.empty() ? name : what + "." + name);
        }
        return object;
    }
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
        json array = json::array();
        std::size_t i = 0;
        for (py::handle item : value)
            array.push_back(to_json(item, str_cat(what, "[", i++, "]")));
        return array;
    }
    // NumPy scalars and arrays (a colour as numpy.array([1, 0, 0, 1])).
    if (py::hasattr(value, "tolist") && py::hasattr(value, "dtype"))
        return to_json(value.attr("tolist")(), what);
    throw Error(what.empty() ? "value" : what,
                str_cat("cannot be stored in JSON (",
                        std::string(py::str(py::type::of(value).attr("__name__"))), ")"));
}

py::object from_json(const json& j) {
    switch (j.type()) {
        case json::value_t::null:
            return py::none();
        case json::value_t::boolean:
            return py::bool_(j.get<bool>());
        case json::value_t::number_integer:
            return py::int_(j.get<std::int64_t>());
        case json::value_t::number_unsigned:
            return py::int_(j.get<std::uint64_t>());
        case json::value_t::number_float:
            return py::float_(j.get<double>());
        case json::value_t::string:
            return py::str(j.get_ref<const std::string&>());
        case json::value_t::array: {
            py::list list;
            for (const json& item : j) list.append(from_json(item));
            return list;
        }
        case json::value_t::object: {
            py::dict dict;
            for (const auto& [key, item] : j.items())
                dict[py::str(key)] = from_json(item);
            return dict;
        }
        default:
            break;
    }
    return py::none();
}

// A str holds JSON text (comments allowed, as in files); anything else is converted.
json json_argument(py::handle value, const std::string& what) {
    if (!py::isinstance<py::str>(value)) return to_json(value, "");
    try {
        return json::parse(value.cast<std::string>(), nullptr, true, true);
    } catch (const json::exception& e) {
        std::string message = e.what();
        std::size_t end = message.find("] ");
        if (message.starts_with("[json.exception") && end != std::string::npos)
            message.erase(0, end + 2);
        for (char& c : message)
            if (c == '\n' || c == '\r') c = ' ';
        throw Error(what, message);
    }
}

std::string fspath(py::handle path) {
    return py::str(py::module_::import("os").attr("fspath")(path));
}

// ---- Volumes --------------------------------------------------------------------------

// A volume as Python holds it: the voxels as given (or read), and what rendering derives
// from them, made on the first frame: the value range of a wrapped array, a copy with
// finite voxels if a float volume has NaN or infinities (as `volvis render` makes them,
// leaving the given voxels alone), and the renderer's FrameCache. One frame at a time
// renders a volume; the mutex is taken with the GIL released.
struct PyVolume {
    std::shared_ptr<Volume> volume;
    py::object base;  // the NumPy array wrapped, or None
    bool ranged = false;

    std::mutex mutex;
    std::shared_ptr<const Volume> renderable;
    std::unique_ptr<FrameCache> frames;

    // Needs the mutex (or no other thread to know the volume yet).
    void update_range() {
        if (!ranged) volume->update_range();
        ranged = true;
    }
    FrameCache& prepare() {
        update_range();
        if (!frames) {
            renderable = volume;
            if (volume->type() == VoxelType::Float32) {
                const float* v = volume->data<float>();
                bool finite = true;
                for (std::size_t i = 0, n = volume->voxel_count(); i < n && finite; ++i)
                    finite = std::isfinite(v[i]);
                if (!finite) {
                    auto copy = std::make_shared<Volume>(*volume);
                    make_voxels_finite(*copy);
                    renderable = std::move(copy);
                }
            }
            frames = std::make_unique<FrameCache>(renderable);
        }
        return *frames;
    }
    ValueRange range() {
        py::gil_scoped_release nogil;
        std::lock_guard lock(mutex);
        update_range();
        return volume->range();
    }
};

std::shared_ptr<PyVolume> owned_volume(Volume volume) {
    auto v = std::make_shared<PyVolume>();
    v->volume = std::make_shared<Volume>(std::move(volume));
    v->base = py::none();
    v->ranged = true;  // readers and phantoms set the range
    return v;
}

std::optional<VoxelType> voxel_type_of(const py::dtype& dtype) {
    const char kind = dtype.kind();
    const py::ssize_t size = dtype.itemsize();
    if (kind == 'u' && size == 1) return VoxelType::UInt8;
    if (kind == 'i' && size == 2) return VoxelType::Int16;
    if (kind == 'u' && size == 2) return VoxelType::UInt16;
    if (kind == 'f' && size == 4) return VoxelType::Float32;
    return std::nullopt;
}

Vec3f spacing_argument(const std::array<double, 3>& s) {
    return {float(s[0]), float(s[1]), float(s[2])};
}

// Volume(array, spacing, copy, dtype): a C-contiguous, aligned, native-endian array of a
// voxel type is wrapped as it is; any other is copied once, into a fresh C-ordered array
// of the voxel type (`dtype`, else the array's own), which the volume then wraps.
std::shared_ptr<PyVolume> wrap_array(py::object object,
                                     const std::array<double, 3>& spacing, bool copy,
                                     py::object dtype_argument) {
    py::module_ numpy = py::module_::import("numpy");
    py::array array = numpy.attr("asarray")(object);
    if (array.ndim() != 3)
        throw Error("volvis.Volume",
                    str_cat("expected a 3D array indexed [z, y, x], got ", array.ndim(),
                            " dimensions"));
    py::dtype dtype = dtype_argument.is_none()
                          ? array.dtype()
                          : py::dtype::from_args(numpy.attr("dtype")(dtype_argument));
    std::optional<VoxelType> type = voxel_type_of(dtype);
    if (!type)
        throw Error("volvis.Volume",
                    str_cat("dtype ", std::string(py::str(dtype)),
                            " is not a voxel type (uint8, int16, uint16, float32); pass "
                            "dtype= to convert"));
    py::dtype native = py::dtype(std::string(to_string(*type)));
    const int flags = array.flags();
    const bool usable = (flags & py::array::c_style) &&
                        (flags & py::detail::npy_api::NPY_ARRAY_ALIGNED_) &&
                        array.dtype().equal(native);
    if (copy || !usable)
        array = numpy.attr("array")(array, py::arg("dtype") = native,
                                    py::arg("order") = "C", py::arg("copy") = true);
    for (int a = 0; a < 3; ++a)
        if (array.shape(a) > INT_MAX)
            throw Error("volvis.Volume", "a dimension exceeds 2^31 - 1 voxels");
    Vec3i dims{int(array.shape(2)), int(array.shape(1)), int(array.shape(0))};
    // The array may be read-only: the library writes no voxels of a const Volume, and
    // this module hands out no other.
    auto* bytes = static_cast<std::byte*>(const_cast<void*>(array.data()));
    std::size_t size = std::size_t(array.nbytes());
    // The owner holds a reference to the array, dropped with the GIL held.
    auto* reference = new py::object(array);
    std::shared_ptr<const void> owner(reference->ptr(), [reference](const void*) {
        py::gil_scoped_acquire gil;
        delete reference;
    });
    auto v = std::make_shared<PyVolume>();
    v->volume =
        std::make_shared<Volume>(dims, *type, spacing_argument(spacing),
                                 std::span<std::byte>(bytes, size), std::move(owner));
    v->base = array;
    return v;
}

py::buffer_info volume_buffer(PyVolume& v) {
    const Volume& volume = *v.volume;
    const Vec3i d = volume.dims();
    const py::ssize_t item = py::ssize_t(voxel_size(volume.type()));
    const char* format = "B";
    switch (volume.type()) {
        case VoxelType::UInt8:
            format = "B";
            break;
        case VoxelType::UInt16:
            format = "H";
            break;
        case VoxelType::Int16:
            format = "h";
            break;
        case VoxelType::Float32:
            format = "f";
            break;
    }
    // Read-only: the range and what the renderer derived from the voxels stay true.
    return py::buffer_info(const_cast<std::byte*>(volume.bytes().data()), item, format, 3,
                           {py::ssize_t(d.z), py::ssize_t(d.y), py::ssize_t(d.x)},
                           {item * d.x * d.y, item * d.x, item}, /*readonly=*/true);
}

// "--early-termination" for early_termination.
std::string flag_name(std::string name) {
    for (char& c : name)
        if (c == '_') c = '-';
    return "--" + name;
}

// Runs set(), turning a value of the wrong type into an Error naming the option.
template <typename Set>
void set_option(const std::string& name, py::handle value, Set set) {
    try {
        set();
    } catch (const py::cast_error&) {
        throw Error(flag_name(name),
                    str_cat("wrong type ",
                            std::string(py::str(py::type::of(value).attr("__name__")))));
    }
}

io::ReadOptionsText read_options_text(py::kwargs options) {
    io::ReadOptionsText text;
    auto string_of = [](py::handle value, char separator) {
        // A sequence of numbers becomes "AxBxC" or "A,B,C", as on the command line.
        if (py::isinstance<py::str>(value)) return value.cast<std::string>();
        std::string joined;
        for (py::handle item : value) {
            if (!joined.empty()) joined += separator;
            joined += std::string(py::str(item));
        }
        return joined;
    };
    for (auto [key, value] : options) {
        const std::string name = key.cast<std::string>();
        if (value.is_none()) continue;
        set_option(name, value, [&, &value = value] {
            if (name == "raw_dims")
                text.raw_dims = string_of(value, 'x');
            else if (name == "raw_type")
                text.raw_type =
                    py::isinstance<py::str>(value)
                        ? value.cast<std::string>()
                        : std::string(py::str(
                              py::module_::import("numpy").attr("dtype")(value).attr(
                                  "name")));
            else if (name == "byte_order")
                text.byte_order = value.cast<std::string>();
            else if (name == "header_bytes")
                text.header_bytes = value.cast<std::uint64_t>();
            else if (name == "spacing")
                text.spacing = string_of(value, ',');
            else if (name == "slice_stack")
                text.slice_stack = value.cast<bool>();
            else if (name == "max_memory")
                text.max_memory = py::isinstance<py::str>(value)
                                      ? value.cast<std::string>()
                                      : std::to_string(value.cast<std::uint64_t>());
            else if (name == "series")
                text.series = value.cast<std::string>();
            else if (name == "frame_group")
                text.frame_group = value.cast<int>();
            else if (name == "channel")
                text.channel = value.cast<int>();
            else if (name == "time")
                text.time = value.cast<int>();
            else
                throw Error(
                    "volvis.read",
                    str_cat("unknown option '", name,
                            "' (known: raw_dims, raw_type, byte_order, header_bytes, "
                            "spacing, slice_stack, max_memory, series, frame_group, "
                            "channel, time)"));
        });
    }
    return text;
}

// ---- Images ---------------------------------------------------------------------------

struct PyImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // straight RGBA, rows top to bottom
    RenderStats stats;
    Scene scene;  // as rendered: resolved for the volume
};

[[noreturn]] void throw_png_error(png_structp, png_const_charp message) {
    throw Error("PNG", message);
}
void ignore_png_warning(png_structp, png_const_charp) {}

std::string encode_png(const PyImage& image) {
    std::string out;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr,
                                              throw_png_error, ignore_png_warning);
    png_infop info = png_create_info_struct(png);
    try {
        png_set_write_fn(
            png, &out,
            [](png_structp p, png_bytep data, png_size_t n) {
                static_cast<std::string*>(png_get_io_ptr(p))
                    ->append(reinterpret_cast<const char*>(data), n);
            },
            [](png_structp) {});
        png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
                     PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_write_info(png, info);
        for (int y = 0; y < image.height; ++y)
            png_write_row(png, image.rgba.data() + std::size_t(y) * image.width * 4);
        png_write_end(png, nullptr);
    } catch (...) {
        png_destroy_write_struct(&png, &info);
        throw;
    }
    png_destroy_write_struct(&png, &info);
    return out;
}

// ---- Rendering ------------------------------------------------------------------------

// The keyword arguments of render(): the flags of `volvis render` by name, dashes as
// underscores: those of the table of scene parameters, size, tf and threads.
std::string render_option_names() {
    std::string names;
    for (const SceneParameter& p : scene_parameters())
        if (!p.flag.empty()) {
            std::string name(p.flag.substr(2));
            std::replace(name.begin(), name.end(), '-', '_');
            names += (names.empty() ? "" : ", ") + name;
        }
    return names + ", size, tf, threads";
}

struct RenderRequest {
    nlohmann::json patch = nlohmann::json::object();  // over the scene
    std::variant<std::monostate, std::string, TransferFunction1D> tf;
    int threads = 0;
};

// Text as on the command line: a str as it is, a sequence of numbers joined ("1,0.5,0").
std::string flag_text(py::handle value, char separator) {
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::int_>(value)) return std::string(py::str(value));
    std::string joined;
    for (py::handle item : value) {
        if (!joined.empty()) joined += separator;
        joined += std::string(py::str(item));
    }
    return joined;
}

// Clipping planes as --clip-plane takes them: one (nx, ny, nz, d) or a sequence of them.
std::vector<std::string> plane_texts(py::handle value) {
    if (py::isinstance<py::str>(value)) return {value.cast<std::string>()};
    std::vector<std::string> texts;
    bool nested = false;
    for (py::handle item : value)
        nested |= !py::isinstance<py::float_>(item) && !py::isinstance<py::int_>(item);
    if (!nested) return {flag_text(value, ',')};
    for (py::handle plane : value) texts.push_back(flag_text(plane, ','));
    return texts;
}

RenderRequest render_request(const py::kwargs& kwargs) {
    RenderRequest r;
    for (auto [key, value] : kwargs) {
        const std::string name = key.cast<std::string>();
        if (value.is_none()) continue;
        set_option(name, value, [&, &value = value] {
            const std::string flag = flag_name(name);
            // A number, or text that is one ("30"), as on the command line.
            auto number = [&] {
                try {
                    return float(py::float_(py::reinterpret_borrow<py::object>(value)));
                } catch (const py::error_already_set&) {
                    throw Error(flag, str_cat("'", std::string(py::str(value)),
                                              "' is not a number"));
                }
            };
            if (const SceneParameter* p = scene_parameter_of_flag(flag)) {
                FlagValue given;
                if (p->holds<bool>())
                    given.on = value.cast<bool>();  // False turns the setting off
                else if (p->holds<float>() || p->holds<std::optional<float>>())
                    given.number = number();
                else if (p->holds<Rgb>() || p->holds<Rgba>() ||
                         p->holds<std::optional<CropBox>>())
                    given.text = flag_text(value, ',');
                else if (p->holds<std::vector<ClipPlane>>())
                    given.texts = plane_texts(value);
                else if (p->holds<int>())
                    given.text = std::string(py::str(value));  // samples=64
                else if (py::isinstance<py::str>(value))
                    given.text = value.cast<std::string>();  // a name
                else
                    throw Error(flag, str_cat("expected a name, not ",
                                              std::string(py::str(value))));
                add_scene_override(r.patch, *p, given);
            } else if (name == "size") {
                add_size_override(r.patch, flag_text(value, 'x'));  // 256, (320, 240)
            } else if (name == "tf") {
                if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
                    r.tf = fspath(value);
                else if (py::isinstance<TransferFunction1D>(value))
                    r.tf = value.cast<TransferFunction1D>();
                else
                    r.tf = transfer_function_from_json(to_json(value, "tf"), "tf");
            } else if (name == "threads") {
                float threads = number();
                if (threads != std::floor(threads) || threads < 0.f || threads > 1024.f)
                    throw Error("--threads",
                                str_cat("'", std::string(py::str(value)),
                                        "' is not a whole number in [0, 1024]"));
                r.threads = int(threads);
            } else {
                throw Error("volvis.render",
                            str_cat("unknown option '", name,
                                    "' (known: ", render_option_names(), ")"));
            }
        });
    }
    return r;
}

// Python's main thread (threading.main_thread().ident), set when the module loads.
unsigned long main_thread_ident = 0;

// Ctrl-C while a frame renders. Python's SIGINT handler only notes the signal, for the
// main thread to act on when it next runs Python, which it does not before the frame is
// done. So while the main thread renders, a handler of ours cancels the frame and hands
// the signal on to Python's. (Frames rendered by other threads are not cancelled.)
std::atomic<std::atomic<bool>*> sigint_cancels{nullptr};
struct sigaction python_sigint;

extern "C" void cancel_on_sigint(int signal, siginfo_t* info, void* context) {
    if (std::atomic<bool>* cancel = sigint_cancels.load()) cancel->store(true);
    if (python_sigint.sa_flags & SA_SIGINFO)
        python_sigint.sa_sigaction(signal, info, context);
    else if (python_sigint.sa_handler != SIG_DFL && python_sigint.sa_handler != SIG_IGN)
        python_sigint.sa_handler(signal);
}

// Installs cancel_on_sigint for its lifetime, in the main thread and only over a handler
// (Python's, unless the program changed it).
class CancelOnSigint {
  public:
    explicit CancelOnSigint(std::atomic<bool>& cancel) {
        if (PyThread_get_thread_ident() != main_thread_ident) return;
        struct sigaction current {};
        if (sigaction(SIGINT, nullptr, &current) != 0) return;
        if (!(current.sa_flags & SA_SIGINFO) &&
            (current.sa_handler == SIG_DFL || current.sa_handler == SIG_IGN))
            return;
        python_sigint = current;
        sigint_cancels = &cancel;
        struct sigaction ours {};
        ours.sa_sigaction = cancel_on_sigint;
        ours.sa_flags = (current.sa_flags | SA_SIGINFO) & ~SA_RESETHAND;
        sigemptyset(&ours.sa_mask);
        installed_ = sigaction(SIGINT, &ours, nullptr) == 0;
        if (!installed_) sigint_cancels = nullptr;
    }
    ~CancelOnSigint() {
        if (!installed_) return;
        sigaction(SIGINT, &python_sigint, nullptr);
        sigint_cancels = nullptr;
    }
    CancelOnSigint(const CancelOnSigint&) = delete;
    CancelOnSigint& operator=(const CancelOnSigint&) = delete;

  private:
    bool installed_ = false;
};

// What `volvis render` does (apps/volvis/render_command.cpp): the overrides over the scene,
// the transfer function, then the rest resolved for the volume.
PyImage render_volume(PyVolume& v, const Scene& base, const py::kwargs& kwargs) {
    RenderRequest r = render_request(kwargs);
    Scene scene = scene_from_json(r.patch, base);
    apply_flags_to_mode(scene, r.patch, !std::holds_alternative<std::monostate>(r.tf));
    PyImage out;
    {
        py::gil_scoped_release nogil;
        std::lock_guard lock(v.mutex);
        FrameCache& frames = v.prepare();
        if (auto* name = std::get_if<std::string>(&r.tf))
            scene.transfer_function = resolve_transfer_function(*name, frames.volume());
        else if (auto* tf = std::get_if<TransferFunction1D>(&r.tf))
            scene.transfer_function = *tf;
        scene = resolve_scene(scene, frames.volume());
        RenderOptions options;
        options.threads = r.threads;
        std::atomic<bool> cancel{false};
        options.cancel = &cancel;
        CancelOnSigint on_ctrl_c(cancel);
        Image image = frames.render(scene, options, &out.stats);
        if (!out.stats.cancelled) {
            out.width = image.width();
            out.height = image.height();
            out.rgba = image.to_rgba8(scene.image.background);
        }
    }
    if (out.stats.cancelled) {
        // Python's handler has noted the signal: KeyboardInterrupt, or what it raises.
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        throw Error("render", "cancelled by SIGINT");
    }
    out.scene = std::move(scene);
    return out;
}

Scene scene_argument(py::handle value) {
    if (value.is_none()) return {};
    if (py::isinstance<Scene>(value)) return value.cast<Scene>();
    if (py::isinstance<py::dict>(value)) return scene_from_json(to_json(value, ""));
    if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
        return read_scene_file(py::str(py::module_::import("os").attr("fspath")(value)));
    throw Error("scene",
                "expected a dict in the scene-file form, a path or a volvis.Scene");
}

py::tuple rgba_tuple(Rgba c) { return py::make_tuple(c.r, c.g, c.b, c.a); }

}  // namespace

}  // namespace volvis::python

using namespace volvis;
using namespace volvis::python;

PYBIND11_MODULE(_volvis, m) {
    m.doc() = "VolVis, a CPU direct volume renderer: the compiled core of `volvis`.";
    py::register_exception<Error>(m, "Error", PyExc_ValueError);
    main_thread_ident = py::module_::import("threading")
                            .attr("main_thread")()
                            .attr("ident")
                            .cast<unsigned long>();

    // ---- Transfer functions
    py::class_<TransferFunction1D>(m, "TransferFunction", R"(
A 1D transfer function: piecewise-linear RGBA over the data value, given by control
points in data units. TransferFunction(points) takes the JSON form, a list of
{"value": v, "color": [r, g, b, a]}, or a list of (value, (r, g, b, a)) pairs; the
empty function is the unset one that the renderer fills from a preset.)")
        .def(py::init([](py::object points) {
                 json j = json::array();
                 for (py::handle p : points) {
                     if (py::isinstance<py::dict>(p))
                         j.push_back(to_json(p, ""));
                     else {
                         py::tuple t = py::tuple(py::reinterpret_borrow<py::object>(p));
                         if (t.size() != 2)
                             throw Error("transfer_function",
                                         "a point is {\"value\": v, \"color\": [r, g, b, "
                                         "a]} or a pair (value, (r, g, b, a))");
                         j.push_back({{"value", to_json(t[0], "value")},
                                      {"color", to_json(t[1], "color")}});
                     }
                 }
                 return transfer_function_from_json(j, "transfer_function");
             }),
             py::arg("points") = py::list())
        .def_static(
            "from_json",
            [](py::object j) {
                return transfer_function_from_json(json_argument(j, "transfer_function"),
                                                   "transfer_function");
            },
            py::arg("json"),
            "From the JSON form (a list, a {\"points\": ...} object, or JSON text).")
        .def(
            "to_json",
            [](const TransferFunction1D& tf) {
                return from_json(transfer_function_to_json(tf));
            },
            "The JSON form: a list of {\"value\", \"color\"}.")
        .def_static(
            "read",
            [](py::object path) { return read_transfer_function_file(fspath(path)); },
            py::arg("path"), "Reads a --tf JSON file.")
        .def(
            "write",
            [](const TransferFunction1D& tf, py::object path) {
                write_transfer_function_file(tf, fspath(path));
            },
            py::arg("path"))
        .def_static(
            "preset",
            [](const std::string& name, py::object over) {
                ValueRange range;
                if (py::isinstance<PyVolume>(over))
                    range = over.cast<PyVolume&>().range();
                else {
                    auto r = over.cast<std::array<float, 2>>();
                    range = {r[0], r[1]};
                }
                return transfer_function_preset(name, range);
            },
            py::arg("name"), py::arg("range"),
            "A named preset (see presets()) laid over a value range (min, max) or a "
            "volume's range.")
        .def_static("presets",
                    [] {
                        std::vector<std::string> names;
                        for (std::string_view n : transfer_function_preset_names())
                            names.emplace_back(n);
                        return names;
                    })
        .def_property_readonly(
            "points",
            [](const TransferFunction1D& tf) {
                py::list points;
                for (const ControlPoint& p : tf.points())
                    points.append(py::make_tuple(p.value, rgba_tuple(p.color)));
                return points;
            })
        .def(
            "evaluate",
            [](const TransferFunction1D& tf, float value) {
                return rgba_tuple(tf.evaluate(value));
            },
            py::arg("value"), "The colour (r, g, b, a) at a data value.")
        .def(
            "lookup_table",
            [](const TransferFunction1D& tf, float lo, float hi, int n) {
                std::vector<Rgba> table = tf.lookup_table(lo, hi, n);
                py::array_t<float> out({py::ssize_t(table.size()), py::ssize_t(4)});
                auto w = out.mutable_unchecked<2>();
                for (std::size_t i = 0; i < table.size(); ++i) {
                    w(py::ssize_t(i), 0) = table[i].r;
                    w(py::ssize_t(i), 1) = table[i].g;
                    w(py::ssize_t(i), 2) = table[i].b;
                    w(py::ssize_t(i), 3) = table[i].a;
                }
                return out;
            },
            py::arg("lo"), py::arg("hi"), py::arg("n"),
            "n samples over [lo, hi] as an (n, 4) float32 array.")
        .def("__len__", [](const TransferFunction1D& tf) { return tf.points().size(); })
        .def("__bool__", [](const TransferFunction1D& tf) { return !tf.empty(); })
        .def(py::self == py::self)
        .def("__copy__", [](const TransferFunction1D& tf) { return tf; })
        .def("__deepcopy__", [](const TransferFunction1D& tf, py::dict) { return tf; })
        .def("__repr__", [](const TransferFunction1D& tf) {
            return "volvis.TransferFunction(" + transfer_function_to_json(tf).dump() +
                   ")";
        });

    py::class_<TransferFunction2D>(m, "TransferFunction2D", R"(
A 2D transfer function over intensity x gradient magnitude: triangle widgets in the JSON
form of scene files, [{"base": v, "radius": r, "gradient_min": g0, "gradient_max": g1,
"color": [r, g, b], "opacity": a}, ...].)")
        .def(py::init([](py::object widgets) {
                 return transfer_function_2d_from_json(to_json(widgets, ""),
                                                       "transfer_function_2d");
             }),
             py::arg("widgets") = py::list())
        .def_static(
            "from_json",
            [](py::object j) {
                return transfer_function_2d_from_json(
                    json_argument(j, "transfer_function_2d"), "transfer_function_2d");
            },
            py::arg("json"))
        .def("to_json",
             [](const TransferFunction2D& tf) {
                 return from_json(transfer_function_to_json(tf));
             })
        .def("__len__", [](const TransferFunction2D& tf) { return tf.widgets().size(); })
        .def(py::self == py::self)
        .def("__copy__", [](const TransferFunction2D& tf) { return tf; })
        .def("__deepcopy__", [](const TransferFunction2D& tf, py::dict) { return tf; })
        .def("__repr__", [](const TransferFunction2D& tf) {
            return "volvis.TransferFunction2D(" + transfer_function_to_json(tf).dump() +
                   ")";
        });

    // ---- Scenes
    py::class_<Scene>(m, "Scene", R"(
Everything that decides the image besides the volume, as in a scene file
(src/volvis/scene/scene_json.h). Scene(json) takes the JSON form as a dict or JSON text;
every key is optional. Sections read and write as attributes (scene.view.azimuth = 30),
each change checked like a scene file.)")
        .def(py::init([](py::object j) {
                 return j.is_none() ? Scene{}
                                    : scene_from_json(json_argument(j, "scene"));
             }),
             py::arg("json") = py::none())
        .def_static(
            "from_json",
            [](py::object j, std::optional<Scene> defaults) {
                return scene_from_json(json_argument(j, "scene"),
                                       defaults.value_or(Scene{}));
            },
            py::arg("json"), py::arg("defaults") = py::none(),
            "From the JSON form (a dict or JSON text); keys left out keep `defaults`.")
        .def(
            "to_json", [](const Scene& s) { return from_json(scene_to_json(s)); },
            "The JSON form, every key present.")
        .def_static(
            "read", [](py::object path) { return read_scene_file(fspath(path)); },
            py::arg("path"), "Reads a scene file (as `volvis render --scene`).")
        .def(
            "write",
            [](const Scene& s, py::object path) { write_scene_file(s, fspath(path)); },
            py::arg("path"), "Writes a scene file (as `volvis render --dump-scene`).")
        .def(
            "update",
            [](Scene& s, py::object patch) {
                s = scene_from_json(json_argument(patch, "scene"), s);
            },
            py::arg("patch"),
            "Sets the keys of a partial JSON form; on an error the scene is unchanged.")
        .def(
            "resolve",
            [](const Scene& s, PyVolume& v) {
                v.range();
                return resolve_scene(s, *v.volume);
            },
            py::arg("volume"),
            "The scene with the image size, transfer functions and iso value filled in "
            "for the volume where it leaves them unset.")
        .def_property(
            "transfer_function", [](const Scene& s) { return s.transfer_function; },
            [](Scene& s, py::object tf) {
                s.transfer_function =
                    py::isinstance<TransferFunction1D>(tf)
                        ? tf.cast<TransferFunction1D>()
                        : transfer_function_from_json(to_json(tf, "transfer_function"),
                                                      "transfer_function");
            })
        .def_property(
            "transfer_function_2d", [](const Scene& s) { return s.transfer_function_2d; },
            [](Scene& s, py::object tf) {
                s.transfer_function_2d = py::isinstance<TransferFunction2D>(tf)
                                             ? tf.cast<TransferFunction2D>()
                                             : transfer_function_2d_from_json(
                                                   to_json(tf, "transfer_function_2d"),
                                                   "transfer_function_2d");
            })
        .def(py::self == py::self)
        .def("copy", [](const Scene& s) { return s; })
        .def("__copy__", [](const Scene& s) { return s; })
        .def("__deepcopy__", [](const Scene& s, py::dict) { return s; })
        .def("__repr__", [](const Scene& s) {
            return "volvis.Scene(" + scene_to_json(s).dump() + ")";
        });

    // ---- Volumes
    py::class_<PyVolume, std::shared_ptr<PyVolume>>(m, "Volume", py::buffer_protocol(),
                                                    R"(
A volume: a regular grid of voxels (uint8, int16, uint16 or float32) with a spacing.
Volume(array, spacing=(1, 1, 1)) wraps a NumPy array indexed [z, y, x] (x fastest, the
order files store) without copying it when it is C-contiguous, aligned and of a voxel
type in native byte order, and copies it once otherwise (or with copy=True, or to the
type dtype= names). A wrapped array must not change while the volume lives.
numpy.asarray(volume) is a read-only view in the same order. shape is NumPy's
(nz, ny, nx); dims and spacing are (x, y, z), as everywhere else in VolVis.)")
        .def(py::init(&wrap_array), py::arg("array"),
             py::arg("spacing") = std::array<double, 3>{1.0, 1.0, 1.0},
             py::arg("copy") = false, py::arg("dtype") = py::none())
        .def_buffer(&volume_buffer)
        .def_property_readonly("shape",
                               [](const PyVolume& v) {
                                   Vec3i d = v.volume->dims();
                                   return py::make_tuple(d.z, d.y, d.x);
                               })
        .def_property_readonly("dims",
                               [](const PyVolume& v) {
                                   Vec3i d = v.volume->dims();
                                   return py::make_tuple(d.x, d.y, d.z);
                               })
        .def_property_readonly("spacing",
                               [](const PyVolume& v) {
                                   Vec3f s = v.volume->spacing();
                                   return py::make_tuple(s.x, s.y, s.z);
                               })
        .def_property_readonly(
            "dtype",
            [](const PyVolume& v) {
                return py::dtype(std::string(to_string(v.volume->type())));
            })
        .def_property_readonly(
            "range",
            [](PyVolume& v) {
                ValueRange r = v.range();
                return py::make_tuple(r.min, r.max);
            },
            "(min, max) of the finite voxels.")
        .def_property_readonly("nbytes",
                               [](const PyVolume& v) { return v.volume->byte_size(); })
        .def_property_readonly(
            "base", [](const PyVolume& v) { return v.base; },
            "The NumPy array whose memory the volume uses, or None if it has its own.")
        .def("__repr__", [](PyVolume& v) {
            Vec3i d = v.volume->dims();
            Vec3f s = v.volume->spacing();
            return str_cat("volvis.Volume(dims=", d.x, "x", d.y, "x", d.z,
                           ", dtype=", to_string(v.volume->type()), ", spacing=(", s.x,
                           ", ", s.y, ", ", s.z, "))");
        });

    m.def(
        "read",
        [](py::object path, py::kwargs options) {
            io::ReadOptions read = io::parse_read_options(read_options_text(options));
            std::string file = fspath(path);
            Volume volume;
            {
                py::gil_scoped_release nogil;
                volume = io::read_volume(file, read);
            }
            return owned_volume(std::move(volume));
        },
        py::arg("path"), R"(
Reads a volume file of any format `volvis` reads, or "builtin:NAME[:N]". Keyword
options are those of the command line: raw_dims ("256x256x113" or (256, 256, 113)),
raw_type, byte_order, header_bytes, spacing ("1,1,2" or (1, 1, 2)), slice_stack,
max_memory ("8G" or bytes) and series (a DICOM Series Instance UID).)");
    m.def(
        "write",
        [](PyVolume& v, py::object path, bool gzip, const std::string& compression) {
            std::string file = fspath(path);
            io::WriteOptions options;
            options.gzip = gzip;
            options.compression = compression;
            py::gil_scoped_release nogil;
            io::write_volume(*v.volume, file, options);
        },
        py::arg("volume"), py::arg("path"), py::arg("gzip") = false,
        py::arg("compression") = "",
        R"(Writes a volume in the format of the file name's extension, as `volvis convert`
does (.fld, .nrrd/.nhdr, .mha/.mhd, .dat, .raw with a Voreen .dat beside it, .ome.zarr
and the others `volvis convert --help` lists). gzip compresses the voxels where the format
can; compression is an OME-Zarr store's chunk compression: "none", "zlib" or "blosc"
(the default).)");
    m.def(
        "builtin",
        [](const std::string& name, std::optional<int> n) {
            std::string spec = "builtin:" + name + (n ? ":" + std::to_string(*n) : "");
            std::optional<Volume> volume;
            {
                py::gil_scoped_release nogil;
                volume = make_builtin(spec);
            }
            return owned_volume(std::move(*volume));
        },
        py::arg("name"), py::arg("n") = py::none(),
        "A built-in phantom: marschner-lobb (41^3), sphere (64^3), shepp-logan (128^3) "
        "or "
        "ct-like, n voxels a side.");

    // ---- Images
    py::class_<PyImage>(m, "Image", py::buffer_protocol(), R"(
A rendered image: 8-bit straight RGBA over the scene's background, rows top to bottom.
numpy.asarray(image) is an (height, width, 4) uint8 view. stats holds the renderer's
counts and time, scene the scene as rendered (resolved for the volume).)")
        .def_buffer([](PyImage& image) {
            return py::buffer_info(
                image.rgba.data(), 1, "B", 3,
                {py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(4)},
                {py::ssize_t(image.width) * 4, py::ssize_t(4), py::ssize_t(1)});
        })
        .def_readonly("width", &PyImage::width)
        .def_readonly("height", &PyImage::height)
        .def_property_readonly(
            "shape",
            [](const PyImage& i) { return py::make_tuple(i.height, i.width, 4); })
        .def_readonly("scene", &PyImage::scene)
        .def_property_readonly("stats",
                               [](const PyImage& i) {
                                   py::dict d;
                                   d["rays"] = i.stats.rays;
                                   d["samples"] = i.stats.samples;
                                   d["milliseconds"] = i.stats.milliseconds;
                                   return d;
                               })
        .def(
            "png", [](const PyImage& i) { return py::bytes(encode_png(i)); },
            "The image as PNG file bytes.")
        .def(
            "save",
            [](const PyImage& i, py::object path) {
                io::write_png(fspath(path), {i.width, i.height, i.rgba});
            },
            py::arg("path"), "Writes a PNG file, as `volvis render -o` does.")
        .def("_repr_png_", [](const PyImage& i) { return py::bytes(encode_png(i)); })
        .def("__repr__", [](const PyImage& i) {
            return str_cat("volvis.Image(", i.width, "x", i.height, ")");
        });

    // For bench/python_overhead.py and bench/vtk_compare: one frame as `volvis bench`
    // times it, the resolved scene rendered through the volume's FrameCache with nothing
    // around it; returns the milliseconds of that call alone.
    m.def(
        "_bench_frame",
        [](PyVolume& v, const Scene& scene, int threads) {
            py::gil_scoped_release nogil;
            std::lock_guard lock(v.mutex);
            FrameCache& frames = v.prepare();
            RenderOptions options;
            options.threads = threads;
            auto start = std::chrono::steady_clock::now();
            Image image = frames.render(scene, options);
            return std::chrono::duration<double, std::milli>(
                       std::chrono::steady_clock::now() - start)
                .count();
        },
        py::arg("volume"), py::arg("scene"), py::arg("threads") = 0);
    m.def(
        "_render",
        [](PyVolume& v, py::object scene, py::kwargs overrides) {
            return render_volume(v, scene_argument(scene), overrides);
        },
        py::arg("volume"), py::arg("scene") = py::none());
}
