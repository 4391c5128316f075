#include "core/label/manual_database.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <map>

namespace heft {

namespace {

const std::string kSourcePrefix = "snapshot ";

}  // namespace

std::vector<db::TestImage> snapshotImagesFor(const db::ObjectDatabase& source, const std::string& object, int count) {
    auto taught = source.taughtObject(object);
    if (!taught) throw Error(source.path() + " has no taught object '" + object + "'");
    std::vector<const Snapshot*> withImage;
    for (const auto& s : taught->snapshots)
        if (!s.imageJpeg.empty()) withImage.push_back(&s);
    if (withImage.empty()) throw Error("'" + object + "' in " + source.path() + " kept no snapshot images to label");
    size_t n = std::min(withImage.size(), size_t(std::max(1, count)));
    std::vector<db::TestImage> out;
    for (size_t k = 0; k < n; ++k) {
        const Snapshot& s = *withImage[k * withImage.size() / n];
        db::TestImage t;
        t.name = object + " snapshot " + std::to_string(s.number);
        t.source = kSourcePrefix + std::to_string(s.id);
        t.left = cv::imdecode(s.imageJpeg, cv::IMREAD_COLOR);
        out.push_back(std::move(t));
    }
    return out;
}

int buildManualDatabase(const db::ObjectDatabase& source, const std::vector<db::TestImage>& labelled,
                        db::ObjectDatabase& out) {
    std::map<int64_t, std::pair<std::string, const Snapshot*>> byId;
    std::vector<TaughtObject> objects = source.taughtObjects();
    for (const auto& o : objects)
        for (const auto& s : o.snapshots) byId[s.id] = {o.name, &s};
    // Everything checked before anything is written.
    std::map<std::string, std::vector<Snapshot>> perObject;
    for (const auto& img : labelled) {
        if (img.labels.empty() || img.source.rfind(kSourcePrefix, 0) != 0) continue;
        int64_t id = std::stoll(img.source.substr(kSourcePrefix.size()));
        auto it = byId.find(id);
        if (it == byId.end())
            throw Error("test image '" + img.name + "' is snapshot " + std::to_string(id) + ", which " + source.path() +
                        " does not hold (nothing was written)");
        const auto& [object, snap] = it->second;
        if (img.labels.size() != snap->imageSize)
            throw Error("the labels of '" + img.name + "' do not have its snapshot's image size (nothing was written)");
        Snapshot s = *snap;
        s.id = 0;
        for (auto& f : s.features) {
            cv::Point p(std::clamp(int(std::lround(f.feature.left.pt.x)), 0, img.labels.cols - 1),
                        std::clamp(int(std::lround(f.feature.left.pt.y)), 0, img.labels.rows - 1));
            auto c = img.classes.find(img.labels.at<uint8_t>(p));
            bool isObject = c != img.classes.end() && c->second.kind == "object" && c->second.object == object;
            bool isArm = c != img.classes.end() && c->second.kind == "arm";
            f.label = isObject ? FeatureLabel::Object : isArm ? FeatureLabel::Arm : FeatureLabel::Background;
            f.operatorSet = true;
        }
        perObject[object].push_back(std::move(s));
    }
    if (perObject.empty()) throw Error("no labelled snapshot images to build a manual database from");
    int written = 0;
    for (auto& [object, snaps] : perObject) {
        std::sort(snaps.begin(), snaps.end(), [](const Snapshot& a, const Snapshot& b) { return a.number < b.number; });
        for (size_t k = 0; k < snaps.size(); ++k) snaps[k].number = int(k);
        out.storeSession({db::SessionKind::Manual, object, "manual segmentation of " + source.path(), "{}", 0, 0}, snaps,
                         db::ObjectDatabase::OtherSessions::Replace);
        written += int(snaps.size());
    }
    return written;
}

}  // namespace heft
