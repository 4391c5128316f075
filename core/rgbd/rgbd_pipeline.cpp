#include "core/rgbd/rgbd_pipeline.h"

#include "core/error.h"

#include <chrono>

namespace heft {

RgbdSegmentation segmentObjects(const RgbdFrame& frame, const ExtractParams& extract, const RgbdFeatureParams& features) {
    using Clock = std::chrono::steady_clock;
    RgbdSegmentation out;
    out.extraction = extractTableTop(frame.cloud, extract);
    out.extract_ms = out.extraction.ms;
    for (const auto& c : out.extraction.clusters) {
        RgbdSegment s;
        s.cluster = c;
        auto t0 = Clock::now();
        try {
            s.mask = projectClusterMask(frame.cloud, out.extraction.labels, uint32_t(c.id), frame.imageFromCloud,
                                        frame.camera, frame.depthFocal_px);
            auto t1 = Clock::now();
            out.mask_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
            cv::Point2f centre = objectCentreInImage(frame.cloud, out.extraction.labels, uint32_t(c.id),
                                                     out.extraction.plane, frame.imageFromCloud, frame.camera, s.mask.mask);
            s.view = extractObjectView(frame.image, s.mask.mask, features, nullptr, &centre);
            out.features_ms += std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
            if (s.view.keypoints.size() < 5)
                s.problem = "cluster " + std::to_string(c.id) + ": only " + std::to_string(s.view.keypoints.size()) +
                            " keypoints in its mask (untextured?)";
        } catch (const Error& e) {
            s.problem = e.what();
        }
        out.segments.push_back(std::move(s));
    }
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
