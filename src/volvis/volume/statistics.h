// Statistics of a volume's values: the mean, and a histogram over a value interval that
// both `volvis info` and the transfer-function editor draw.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "volvis/volume/volume.h"

namespace volvis {

// The mean voxel value, summed in double; NaN voxels are skipped (0 if there are none
// else).
double mean_value(const Volume& volume);

// Counts of values in `bin_count` equal-width bins over [range.min, range.max]. Bin i
// covers [lower(i), lower(i + 1)); the last bin also holds range.max. Values outside the
// range and NaN are not counted. A range with min == max has all its values in bin 0.
class Histogram1D {
  public:
    // Throws Error unless bin_count >= 1 and the range is finite with min <= max.
    Histogram1D(int bin_count, ValueRange range);
    // The histogram of every voxel over the volume's value range.
    static Histogram1D of(const Volume& volume, int bin_count);

    void add(float value);
    // Adds every voxel of `volume`.
    void add(const Volume& volume);

    int bin_count() const { return int(counts_.size()); }
    ValueRange range() const { return range_; }
    std::span<const std::uint64_t> counts() const { return counts_; }
    std::uint64_t count(int bin) const { return counts_[std::size_t(bin)]; }
    std::uint64_t total() const { return total_; }
    std::uint64_t max_count() const;

    // The bin that holds `value`, or -1 if it is outside the range or NaN.
    int bin_of(float value) const;
    // The lowest value in `bin` (bin_count() gives range.max), and the bin's centre.
    float lower(int bin) const;
    float center(int bin) const;

  private:
    std::vector<std::uint64_t> counts_;
    ValueRange range_;
    std::uint64_t total_ = 0;
};

}  // namespace volvis
