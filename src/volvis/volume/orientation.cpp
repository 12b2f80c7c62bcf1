#include "volvis/volume/orientation.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace volvis {

namespace {

// The letter of each patient axis, by the sign of the direction along it.
constexpr char kPositive[] = {'L', 'P', 'S'};
constexpr char kNegative[] = {'R', 'A', 'I'};

}  // namespace

std::string anatomical_code(const std::array<Vec3d, 3>& axes) {
    // The axes that point most clearly along a patient axis choose first, so that an
    // oblique axis does not take the patient axis that another lies along.
    std::array<int, 3> order{0, 1, 2};
    auto largest = [&](int a) {
        const Vec3d& v = axes[std::size_t(a)];
        return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return largest(a) > largest(b); });
    std::string code = "???";
    bool taken[3] = {false, false, false};
    for (int a : order) {
        const Vec3d& v = axes[std::size_t(a)];
        int best = -1;
        for (int p = 0; p < 3; ++p)
            if (!taken[p] && (best < 0 || std::abs(v[p]) > std::abs(v[best]))) best = p;
        taken[best] = true;
        code[std::size_t(a)] = v[best] >= 0.0 ? kPositive[best] : kNegative[best];
    }
    return code;
}

std::optional<std::array<Vec3d, 3>> axes_of_code(std::string_view code) {
    if (code.size() != 3) return std::nullopt;
    std::array<Vec3d, 3> axes{};
    bool seen[3] = {false, false, false};
    for (std::size_t a = 0; a < 3; ++a) {
        char letter = char(std::toupper(static_cast<unsigned char>(code[a])));
        int axis = -1;
        double sign = 0.0;
        for (int p = 0; p < 3; ++p) {
            if (letter == kPositive[p]) axis = p, sign = 1.0;
            if (letter == kNegative[p]) axis = p, sign = -1.0;
        }
        if (axis < 0 || seen[axis]) return std::nullopt;
        seen[axis] = true;
        axes[a][axis] = sign;
    }
    return axes;
}

bool axis_aligned(const Orientation& orientation) {
    for (int a = 0; a < 3; ++a)
        for (int p = 0; p < 3; ++p)
            if (std::abs(orientation.axes[std::size_t(a)][p] - (a == p ? 1.0 : 0.0)) >
                1e-9)
                return false;
    return true;
}

bool left_handed(const std::array<Vec3d, 3>& axes) {
    return dot(axes[0], cross(axes[1], axes[2])) < 0.0;
}

std::optional<std::array<Vec3d, 3>> patient_axes_in_volume(
    const std::array<Vec3d, 3>& axes) {
    // The inverse of the matrix with columns a, b, c has rows (b x c, c x a, a x b) / det.
    const Vec3d &a = axes[0], &b = axes[1], &c = axes[2];
    const Vec3d rows[3] = {cross(b, c), cross(c, a), cross(a, b)};
    double det = dot(a, rows[0]);
    if (!std::isfinite(det) || std::abs(det) < 1e-12) return std::nullopt;
    std::array<Vec3d, 3> columns;
    for (int p = 0; p < 3; ++p)
        columns[std::size_t(p)] = Vec3d(rows[0][p], rows[1][p], rows[2][p]) * (1.0 / det);
    return columns;
}

}  // namespace volvis
