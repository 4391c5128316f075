// A parameter set as `--set name=value` lines (or a `--params` JSON object) reaches the registry:
// whatever the registry accepts, the stages must then run on without an OpenCV assertion, an
// exhausted memory or a crash (issue 41: ranges a run survives). The stages here are those a
// parameter reaches on every teaching and recognition: SIFT, stereo matching, and recognition
// of an image against a small learned database.
#include "core/calibration.h"
#include "core/recog/recognizer.h"
#include "core/recog/stereo_scene.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"
#include "fuzz_target.h"
#include "hw/settings.h"

#include <opencv2/imgproc.hpp>

#include <functional>
#include <sstream>
#include <vector>

namespace {

// A textured 192 x 144 scene and its right view 6 px to the left: features and disparities.
struct Scene {
    cv::Mat left, right;
    heft::StereoCalibration calibration;
    Scene() {
        cv::Mat noise(144, 192 + 6, CV_8U);
        cv::RNG rng(41);
        rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
        cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
        cv::cvtColor(noise(cv::Rect(6, 0, 192, 144)), left, cv::COLOR_GRAY2BGR);
        cv::cvtColor(noise(cv::Rect(0, 0, 192, 144)), right, cv::COLOR_GRAY2BGR);
        calibration = heft::StereoCalibration::rectified(left.size(), 200, 200, 96, 72, 0.12);
    }
};

// Two objects learned from halves of the left image's features.
heft::db::ObjectFeatureSet learned(const heft::ImageFeatures& f, cv::Size size) {
    heft::db::ObjectFeatureSet set;
    set.objectNames = {"left half", "right half"};
    set.descriptors = f.descriptors.clone();
    for (size_t i = 0; i < f.keypoints.size(); ++i) {
        const int object = f.keypoints[i].pt.x < float(size.width) / 2 ? 0 : 1;
        set.objectOf.push_back(object), set.snapshotOf.push_back(object + 1), set.pointOf.push_back(int64_t(i));
        set.keypoints.push_back(f.keypoints[i].pt), set.sizes_px.push_back(f.keypoints[i].size);
        set.positions_m.push_back(Eigen::Vector3f::Constant(NAN)), set.imageSizeOf.push_back(size);
    }
    return set;
}

void runStages(const heft::hw::Settings& s) {
    static const Scene scene;
    const heft::SiftExtractor sift(s.sift);
    const heft::ImageFeatures features = sift.extract(scene.left);
    heft::StereoFeatureExtractor(s.sift, s.stereo, scene.calibration).process(scene.left, scene.right);
    if (features.keypoints.empty()) return;
    heft::Recognizer recognizer(learned(features, scene.left.size()), s.recog);
    recognizer.recognize(heft::imageScene(sift.extract(scene.right), scene.right.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    heft::hw::Settings settings;
    bool accepted = false;
    heft::fuzz::expectCleanRefusal(
        [&] {
            if (!text.empty() && text[0] == '{') {
                settings.registry().setFromJson(text, "the parameter set");
            } else {
                // A name the registry does not know stands for one it does (picked by its bytes), so
                // that mutations reach values rather than only "unknown parameter".
                const auto& known = settings.registry().list();
                std::vector<std::string> lines;
                std::istringstream in(text);
                for (std::string line; std::getline(in, line) && lines.size() < 16;) {
                    const size_t eq = line.find('=');
                    if (eq == std::string::npos) continue;
                    std::string name = line.substr(0, eq);
                    if (!settings.registry().has(name)) name = known[std::hash<std::string>()(name) % known.size()].name;
                    lines.push_back(name + "=" + line.substr(eq + 1));
                }
                settings.registry().setAssignments(lines);
            }
            settings.validate();
            accepted = true;
        },
        "");
    if (!accepted) return 0;
    // Accepted: the stages may still refuse an input (heft::Error), never fail inside a library.
    heft::fuzz::expectCleanRefusal([&] { runStages(settings); }, "");
    return 0;
}
