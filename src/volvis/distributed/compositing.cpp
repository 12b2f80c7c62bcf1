#include "volvis/distributed/compositing.h"

#include <algorithm>
#include <limits>

namespace volvis::distributed {

CompositeOp composite_op(RenderMode mode) {
    switch (mode) {
        case RenderMode::Mip:
            return CompositeOp::Maximum;
        case RenderMode::Slicer:
        case RenderMode::Isosurface:
            return CompositeOp::Nearest;
        case RenderMode::Composite:
        case RenderMode::TransferFunction2D:
        case RenderMode::PathTrace:  // not rendered in parts (render() refuses)
            break;
    }
    return CompositeOp::Over;
}

int channels(CompositeOp op) { return op == CompositeOp::Over ? 4 : 5; }

std::vector<float> to_fragments(const Image& image, CompositeOp op) {
    std::vector<float> out;
    to_fragments(image, op, out);
    return out;
}

void to_fragments(const Image& image, CompositeOp op, std::vector<float>& out) {
    const int c = channels(op);
    out.resize(std::size_t(image.width()) * image.height() * std::size_t(c));
    float* f = out.data();
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x, f += c) {
            const Rgba& p = image.at(x, y);
            f[0] = p.r, f[1] = p.g, f[2] = p.b, f[3] = p.a;
            if (c == 5)
                f[4] = image.has_depth() ? image.depth(x, y)
                                         : std::numeric_limits<float>::infinity();
        }
}

Image from_fragments(std::span<const float> fragments, int width, int height,
                     CompositeOp op) {
    Image image;
    from_fragments(fragments, width, height, op, image);
    return image;
}

void from_fragments(std::span<const float> fragments, int width, int height,
                    CompositeOp op, Image& image) {
    const std::size_t c = std::size_t(channels(op));
    if (image.width() != width || image.height() != height || image.has_depth())
        image = Image(width, height, false, Image::Unwritten{});  // all written below
    const float* f = fragments.data();
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x, f += c) image.at(x, y) = {f[0], f[1], f[2], f[3]};
}

void combine(CompositeOp op, const float* front, const float* back, float* out,
             std::size_t pixels) {
    switch (op) {
        case CompositeOp::Over:
            // Premultiplied front-to-back "over": the back seen through the front.
            for (std::size_t i = 0; i < 4 * pixels; i += 4) {
                const float through = 1.f - front[i + 3];
                for (std::size_t k = 0; k < 4; ++k)
                    out[i + k] = front[i + k] + through * back[i + k];
            }
            return;
        case CompositeOp::Nearest:
            for (std::size_t i = 0; i < 5 * pixels; i += 5)
                if (!(front[i + 4] <= back[i + 4]))
                    std::copy(back + i, back + i + 5, out + i);
                else if (out != front)
                    std::copy(front + i, front + i + 5, out + i);
            return;
        case CompositeOp::Maximum:
            for (std::size_t i = 0; i < 5 * pixels; i += 5) {
                const bool f = front[i + 3] > 0.f, b = back[i + 3] > 0.f;
                const bool take_front =
                    f && (!b || front[i] > back[i] ||
                          (front[i] == back[i] && front[i + 4] <= back[i + 4]));
                if (!take_front)
                    std::copy(back + i, back + i + 5, out + i);
                else if (out != front)
                    std::copy(front + i, front + i + 5, out + i);
            }
            return;
    }
}

namespace {

// The pixels group g holds after the rounds before `round`, and in which half of them it
// keeps in round `round`: the lower where bit `round` of g is clear.
PixelRange held(int group, int rounds, std::size_t pixels) {
    PixelRange r{0, pixels};
    for (int i = 0; i < rounds; ++i) {
        const std::size_t middle = r.begin + r.size() / 2;
        if (group >> i & 1)
            r.begin = middle;
        else
            r.end = middle;
    }
    return r;
}

int round_count(const KdSplit& split) {
    int rounds = 0;
    while ((1 << rounds) < split.groups()) ++rounds;
    return rounds;
}

}  // namespace

CompositePlan composite_plan(const KdSplit& split, const VisibilityOrder& order, int rank,
                             std::size_t pixels) {
    CompositePlan plan;
    const int group = split.group_of(rank), first = split.first_brick(group);
    if (rank != first) {
        plan.fold_to = first;
        return plan;
    }
    if (split.first_brick(group + 1) - first == 2) {
        plan.fold_from = first + 1;
        plan.fold_front = order.in_front(split, rank, first + 1);
    }
    const int rounds = round_count(split);
    for (int i = 0; i < rounds; ++i) {
        SwapRound r;
        r.partner = split.first_brick(group ^ (1 << i));
        const PixelRange now = held(group, i, pixels), mine = held(group, i + 1, pixels);
        r.keep = mine;
        r.give = mine.begin == now.begin ? PixelRange{mine.end, now.end}
                                         : PixelRange{now.begin, mine.begin};
        r.front = order.in_front(split, rank, r.partner);
        plan.rounds.push_back(r);
    }
    plan.result = held(group, rounds, pixels);
    return plan;
}

std::vector<PixelRange> result_ranges(const KdSplit& split, std::size_t pixels) {
    std::vector<PixelRange> ranges(std::size_t(split.count()));
    const int rounds = round_count(split);
    for (int g = 0; g < split.groups(); ++g)
        ranges[std::size_t(split.first_brick(g))] = held(g, rounds, pixels);
    return ranges;
}

}  // namespace volvis::distributed
