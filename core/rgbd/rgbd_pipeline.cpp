#include "core/rgbd/rgbd_pipeline.h"

#include "core/error.h"

#include <chrono>

namespace heft {

using Clock = std::chrono::steady_clock;

RgbdSegmentation maskObjects(const RgbdFrame& frame, const ExtractParams& extract) {
    RgbdSegmentation out;
    out.extraction = extractTableTop(frame.cloud, extract);
    out.extract_ms = out.extraction.ms;
    auto t0 = Clock::now();
    for (const auto& c : out.extraction.clusters) {
        RgbdSegment s;
        s.cluster = c;
        try {
            s.mask = projectClusterMask(frame.cloud, out.extraction.labels, uint32_t(c.id), frame.imageFromCloud,
                                        frame.camera, frame.depthFocal_px);
            s.centre = objectCentreInImage(frame.cloud, out.extraction.labels, uint32_t(c.id), out.extraction.plane,
                                           frame.imageFromCloud, frame.camera, s.mask.mask);
        } catch (const Error& e) {
            s.problem = e.what();
        }
        out.segments.push_back(std::move(s));
    }
    out.mask_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
}

void describeObjects(const RgbdFrame& frame, RgbdSegmentation& seg, const RgbdFeatureParams& features) {
    auto t0 = Clock::now();
    for (auto& s : seg.segments) {
        if (s.mask.mask.empty()) continue;  // its problem says why
        s.problem.clear();
        try {
            s.view = extractObjectView(frame.image, s.mask.mask, features, nullptr, &s.centre);
            if (s.view.keypoints.size() < 5)
                s.problem = "cluster " + std::to_string(s.cluster.id) + ": only " +
                            std::to_string(s.view.keypoints.size()) + " keypoints in its mask (untextured?)";
        } catch (const Error& e) {
            s.problem = e.what();
        }
    }
    seg.features_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

RgbdSegmentation segmentObjects(const RgbdFrame& frame, const ExtractParams& extract, const RgbdFeatureParams& features) {
    RgbdSegmentation out = maskObjects(frame, extract);
    describeObjects(frame, out, features);
    return out;
}

int largestSegment(const RgbdSegmentation& s) {
    int best = -1;
    for (size_t i = 0; i < s.segments.size(); ++i)
        if (s.segments[i].problem.empty() && (best < 0 || s.segments[i].cluster.points > s.segments[size_t(best)].cluster.points))
            best = int(i);
    return best;
}

}  // namespace heft
