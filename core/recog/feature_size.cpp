#include "core/recog/feature_size.h"

#include <cmath>
#include <map>

namespace heft {

float physicalSize(float size_px, float z_m, double focal_px) {
    if (!(size_px > 0) || !(z_m > 0) || !(focal_px > 0) || !std::isfinite(z_m) || !std::isfinite(focal_px)) return 0.f;
    return float(double(size_px) * double(z_m) / focal_px);
}

std::vector<float> physicalSizes(const db::ObjectFeatureSet& set) {
    const size_t rows = set.positions_m.size();
    std::vector<float> out(rows, 0.f);
    if (set.sizes_px.size() != rows || set.keypoints.size() != rows || set.snapshotOf.size() != rows) return out;
    // Least squares x = fx * u + cx, u = X / Z, per snapshot.
    struct Sums { double n = 0, u = 0, x = 0, uu = 0, ux = 0; };
    std::map<int64_t, Sums> sums;
    for (size_t r = 0; r < rows; ++r) {
        const auto& p = set.positions_m[r];
        if (!p.allFinite() || !(p.z() > 0)) continue;
        double u = double(p.x()) / double(p.z()), x = set.keypoints[r].x;
        Sums& s = sums[set.snapshotOf[r]];
        s.n += 1, s.u += u, s.x += x, s.uu += u * u, s.ux += u * x;
    }
    std::map<int64_t, double> focal;
    for (const auto& [view, s] : sums) {
        double var = s.uu - s.u * s.u / s.n;
        // Features spread over less than ~1% of the field of view leave the slope undetermined.
        if (s.n >= 2 && var > s.n * 1e-4) focal[view] = (s.ux - s.u * s.x / s.n) / var;
    }
    for (size_t r = 0; r < rows; ++r) {
        auto it = focal.find(set.snapshotOf[r]);
        if (it != focal.end()) out[r] = physicalSize(set.sizes_px[r], set.positions_m[r].z(), it->second);
    }
    return out;
}

}  // namespace heft
