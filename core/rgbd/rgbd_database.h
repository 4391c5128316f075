#pragma once
// The RGB-D objects of the object database and the classifier that recognises them: one place for
// what rgbd-teach, rgbd-recognize and the window's RGB-D dock all do.
#include "core/db/records.h"
#include "core/rgbd/rgbd_classifier.h"
#include "core/rgbd/rgbd_pipeline.h"

namespace heft {

namespace db { class ObjectDatabase; }

// Every RGB-D view of the database with `params.orientation`, built. Throws heft::Error when there
// is none, naming the orientation the database does hold, if any.
RgbdClassifier rgbdClassifierOf(const db::ObjectDatabase& database, const RgbdFeatureParams& params);

// A described segment as the database stores it: its descriptors, 3D position and masked image.
db::RgbdViewRecord rgbdViewRecord(const RgbdSegment& segment, const cv::Mat& image, const std::string& object,
                                  const std::string& source, const std::string& orientation);

}  // namespace heft
