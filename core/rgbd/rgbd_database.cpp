#include "core/rgbd/rgbd_database.h"

#include "core/db/object_database.h"
#include "core/error.h"

#include <set>

namespace heft {

RgbdClassifier rgbdClassifierOf(const db::ObjectDatabase& database, const RgbdFeatureParams& params) {
    RgbdClassifier classifier(params);
    std::set<std::string> other;
    for (const auto& v : database.rgbdViews()) {
        if (v.orientation != params.orientation) {
            other.insert(v.orientation);
            continue;
        }
        ObjectView view;
        view.gray = v.gray, view.color = v.color;
        classifier.addView(v.object, view);
    }
    if (classifier.names().empty())
        throw Error(database.path() + " holds no RGB-D objects with " + params.orientation + " orientation" +
                    (other.empty() ? std::string(" (teach with heft rgbd-teach or the window's RGB-D dock)")
                                   : " (it has " + *other.begin() + " ones: --set rgbd.orientation=" + *other.begin() + ")"));
    classifier.build();
    return classifier;
}

db::RgbdViewRecord rgbdViewRecord(const RgbdSegment& s, const cv::Mat& image, const std::string& object,
                                  const std::string& source, const std::string& orientation) {
    db::RgbdViewRecord v;
    v.object = object, v.source = source, v.orientation = orientation;
    v.gray = s.view.gray, v.color = s.view.color;
    v.x_m = s.cluster.centroid.x(), v.y_m = s.cluster.centroid.y(), v.z_m = s.cluster.centroid.z();
    cv::Mat masked = cv::Mat::zeros(image.size(), image.type());
    image.copyTo(masked, s.mask.mask);
    v.image = masked(s.mask.box).clone();
    return v;
}

}  // namespace heft
