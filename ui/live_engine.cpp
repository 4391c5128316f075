#include "ui/live_engine.h"

#include "core/stereo_matcher.h"
#include "hw/settings.h"
#include "hw/sim/sim_rig.h"
#include "ui/image_convert.h"

namespace heft::ui {

LiveEngine::LiveEngine(const hw::Settings& settings, QObject* parent) : QObject(parent), settings_(settings) {
    qRegisterMetaType<LiveFramePtr>();
}

LiveEngine::~LiveEngine() { stop(); }

void LiveEngine::start() {
    if (running_) return;
    running_ = true;
    thread_ = std::thread([this] { loop(); });
}

void LiveEngine::stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
}

LiveFramePtr LiveEngine::take() {
    std::lock_guard lock(mutex_);
    return std::exchange(pending_, nullptr);
}

void LiveEngine::loop() {
    try {
        auto rig = hw::sim::makeSimRig(settings_.sim);
        rig->arm().execute(rig->defaultMotion());
        StereoFeatureExtractor extractor(settings_.sift, settings_.stereo, rig->calibration());
        const auto& cam = rig->leftCamera();
        while (running_) {
            auto frame = rig->next();
            if (!frame) break;
            StereoFeatureSet set = extractor.process(frame->left, frame->right);
            auto out = std::make_shared<LiveFrame>();
            out->index = frame->index;
            out->time_s = frame->time_s;
            out->left = toQImage(frame->left);
            out->right = toQImage(frame->right);
            out->leftSift = int(set.leftCount);
            out->rightSift = int(set.rightCount);
            out->siftMs = set.sift_ms;
            out->matchMs = set.match_ms;
            for (const auto& f : set.features)
                out->features.push_back({QPointF(f.left.pt.x, f.left.pt.y), QPointF(f.xRight, f.right.pt.y),
                                         float(f.position_m.z()),
                                         QVector3D(float(f.position_m.x()), float(f.position_m.y()),
                                                   float(f.position_m.z()))});
            if (frame->arm) {
                Eigen::Vector3d p = cam.R_cw * frame->arm->position_m + cam.t_cw;
                out->gripperImage = QPointF(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy);
            }
            bool wasEmpty;
            {
                std::lock_guard lock(mutex_);
                wasEmpty = !pending_;
                pending_ = std::move(out);
            }
            ++processed_;
            if (wasEmpty) emit frameAvailable();
        }
    } catch (const std::exception& e) {
        emit failed(QString::fromStdString(e.what()));
    }
    running_ = false;
}

}  // namespace heft::ui
