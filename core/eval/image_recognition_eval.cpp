#include "core/eval/image_recognition_eval.h"

#include "core/error.h"
#include "core/io/json_strict.h"
#include "core/recog/verification.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

namespace heft {

namespace fs = std::filesystem;

namespace {

std::string findImage(const fs::path& dir, const std::string& name) {
    for (const char* ext : {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp", ".JPG", ".JPEG", ".PNG"}) {
        fs::path p = dir / (name + ext);
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) return p.string();
    }
    return {};
}

// Whether segments ab and cd cross or touch (collinear overlaps included).
bool segmentsMeet(cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d d) {
    auto side = [](cv::Point2d p, cv::Point2d q, cv::Point2d r) {
        double v = (q - p).cross(r - p);
        return v > 0 ? 1 : v < 0 ? -1 : 0;
    };
    auto within = [](cv::Point2d p, cv::Point2d q, cv::Point2d r) {  // r on the line pq: inside the box?
        return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
    };
    int d1 = side(a, b, c), d2 = side(a, b, d), d3 = side(c, d, a), d4 = side(c, d, b);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    return (d1 == 0 && within(a, b, c)) || (d2 == 0 && within(a, b, d)) || (d3 == 0 && within(c, d, a)) ||
           (d4 == 0 && within(c, d, b));
}

// The first pair of edges that cross, as "edges i and j" (1-based), or "" for a simple polygon:
// a bow-tie outline has no inside, so its area and overlap would score nothing the author meant.
std::string crossingEdges(const std::vector<cv::Point2f>& poly) {
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) {
            if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a corner
            if (segmentsMeet(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
                return "edges " + std::to_string(i + 1) + " and " + std::to_string(j + 1);
        }
    return {};
}

std::vector<cv::Point2f> readOutline(const nlohmann::json& j, const std::string& where) {
    // A picture's outline is a handful of corners; thousands would make the checks below slow.
    constexpr size_t kMaxOutlinePoints = 256;
    if (!j.is_array()) throw Error(where + ": the outline must be a list of [x, y] points");
    if (j.size() > kMaxOutlinePoints)
        throw Error(where + ": an outline of " + std::to_string(j.size()) + " points; at most " +
                    std::to_string(kMaxOutlinePoints) + " are read");
    std::vector<cv::Point2f> out;
    for (const auto& p : j) {
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
            throw Error(where + ": an outline point must be [x, y] with two numbers, got " + p.dump());
        double x = p[0].get<double>(), y = p[1].get<double>();
        if (!std::isfinite(x) || !std::isfinite(y)) throw Error(where + ": an outline point is not finite");
        out.emplace_back(float(x), float(y));
    }
    if (out.size() < 4)
        throw Error(where + ": an outline needs at least 4 points, got " + std::to_string(out.size()));
    if (std::string crossing = crossingEdges(out); !crossing.empty())
        throw Error(where + ": the outline crosses itself (" + crossing + "); list its corners in order round it");
    if (outlineIoU(out, out) <= 0) throw Error(where + ": the outline encloses no area");
    return out;
}

}  // namespace

std::vector<TruthImage> loadImageTruth(const std::string& truthPath, const std::string& imagesDir,
                                       const std::vector<std::string>& databaseObjects) {
    std::error_code regular;
    if (!fs::is_regular_file(truthPath, regular)) throw Error(truthPath + ": not a truth file (absent, or not a regular file)");
    std::ifstream in(truthPath);
    if (!in) throw Error(truthPath + ": cannot read the truth file");
    std::optional<nlohmann::json> parsed = parseJsonStrict(in, truthPath);
    if (!parsed) throw Error(truthPath + ": not valid JSON");
    nlohmann::json& doc = *parsed;
    if (!doc.is_object() || !doc.contains("queries") || !doc["queries"].is_object())
        throw Error(truthPath + ": expected an object with \"queries\": {image name: [instances]}");
    std::error_code ec;
    if (!fs::is_directory(imagesDir, ec)) throw Error(imagesDir + ": not a folder of images");
    const std::set<std::string> known(databaseObjects.begin(), databaseObjects.end());
    std::vector<TruthImage> images;
    for (const auto& [name, list] : doc["queries"].items()) {
        const std::string where = truthPath + ": image '" + name + "'";
        TruthImage t;
        t.name = name;
        t.path = findImage(imagesDir, name);
        if (t.path.empty()) throw Error(where + ": no image " + name + ".jpg (or .png, ...) in " + imagesDir);
        if (!list.is_array()) throw Error(where + ": expected a list of instances");
        for (size_t k = 0; k < list.size(); ++k) {
            const auto& e = list[k];
            const std::string at = where + ", instance " + std::to_string(k + 1);
            if (!e.is_object()) throw Error(at + ": expected an object with \"model\" and \"corners\"");
            const char* objectKey = e.contains("model") ? "model" : "object";
            const char* outlineKey = e.contains("corners") ? "corners" : "outline";
            if (!e.contains(objectKey)) throw Error(at + ": no \"model\" (an object name, or null for one not in the database)");
            if (!e.contains(outlineKey)) throw Error(at + ": no \"corners\" (the outline, or null: the image shows it somewhere)");
            TruthInstance instance;
            if (!e[objectKey].is_null()) {
                if (!e[objectKey].is_string()) throw Error(at + ": \"model\" must be a name or null");
                instance.object = e[objectKey].get<std::string>();
                if (!known.count(instance.object))
                    throw Error(at + ": object '" + instance.object +
                                "' is not in the database (null marks an object that is not among the models)");
            }
            if (!e[outlineKey].is_null()) instance.outline = readOutline(e[outlineKey], at);
            t.instances.push_back(std::move(instance));
        }
        images.push_back(std::move(t));
    }
    if (images.empty()) throw Error(truthPath + ": no images in \"queries\"");
    return images;
}

std::string truthScoring(const std::vector<TruthImage>& images) {
    size_t outlined = 0, all = 0;
    for (const auto& t : images)
        for (const auto& i : t.instances) outlined += !i.outline.empty(), ++all;
    return outlined == all ? "outline" : outlined == 0 ? "identity" : "mixed";
}

std::vector<TruthImage> withObjectsUnknown(std::vector<TruthImage> images, const std::vector<std::string>& leftOut) {
    const std::set<std::string> out(leftOut.begin(), leftOut.end());
    for (auto& t : images)
        for (auto& i : t.instances)
            if (out.count(i.object)) i.object.clear();
    return images;
}

TruthImage truthFromLabels(const std::string& name, const cv::Mat& labels,
                           const std::vector<std::pair<int, std::string>>& objectClasses,
                           const std::vector<std::string>& databaseObjects) {
    const std::set<std::string> known(databaseObjects.begin(), databaseObjects.end());
    TruthImage t;
    t.name = name;
    for (const auto& [value, object] : objectClasses) {
        std::vector<cv::Point> pixels;
        cv::findNonZero(labels == value, pixels);
        if (pixels.size() < 3) continue;
        std::vector<cv::Point> hull;
        cv::convexHull(pixels, hull);
        TruthInstance instance;
        if (known.count(object)) instance.object = object;
        for (auto p : hull) instance.outline.emplace_back(float(p.x), float(p.y));
        if (instance.outline.size() >= 3) t.instances.push_back(std::move(instance));
    }
    return t;
}

ImageScore scoreImage(const TruthImage& truth, const std::vector<Detection>& detections, double minIoU) {
    ImageScore s;
    s.name = truth.name;
    std::vector<bool> claimed(truth.instances.size(), false);
    for (const auto& d : detections) {
        ScoredDetection sd;
        sd.object = d.object, sd.outline = d.corners, sd.inliers = d.inliers, sd.logNfa = d.logNfa;
        for (size_t k = 0; k < truth.instances.size(); ++k) {
            const auto& t = truth.instances[k];
            if (t.outline.empty()) continue;
            double iou = d.corners.empty() ? 0.0 : outlineIoU(d.corners, t.outline);
            if (!claimed[k] && t.object == d.object && iou >= minIoU && (sd.truth < 0 || iou > sd.iou)) sd.truth = int(k), sd.iou = iou;
        }
        // Identity truth: the product named is the photo's, wherever the detection lies.
        for (size_t k = 0; k < truth.instances.size() && sd.truth < 0; ++k) {
            const auto& t = truth.instances[k];
            if (!t.outline.empty() || t.object.empty() || t.object != d.object) continue;
            if (!claimed[k]) sd.truth = int(k);
            else sd.duplicate = true;
        }
        if (sd.truth >= 0) {
            claimed[size_t(sd.truth)] = true, sd.correct = true, sd.duplicate = false;
        } else {
            for (const auto& t : truth.instances)
                if (!d.corners.empty() && !t.outline.empty()) sd.iou = std::max(sd.iou, outlineIoU(d.corners, t.outline));
        }
        s.detections.push_back(std::move(sd));
    }
    for (size_t k = 0; k < truth.instances.size(); ++k) {
        const auto& t = truth.instances[k];
        if (!t.object.empty()) {
            ++s.known;
            if (!claimed[k]) s.missed.push_back(int(k));
            continue;
        }
        for (const auto& d : detections)
            if (t.outline.empty() || (!d.corners.empty() && outlineOverlap(d.corners, t.outline) > 0.5)) {
                s.unknownCovered.push_back(int(k));  // identity: any detection on its photo
                break;
            }
    }
    return s;
}

void addScore(EvalTotals& totals, const TruthImage& truth, const ImageScore& score) {
    ++totals.images;
    totals.knownInstances += score.known;
    totals.unknownInstances += int(truth.instances.size()) - score.known;
    totals.detections += int(score.detections.size());
    for (const auto& d : score.detections) (d.correct ? totals.correct : d.duplicate ? totals.duplicates : totals.falseDetections)++;
    totals.missed += int(score.missed.size());
    totals.unknownCovered += int(score.unknownCovered.size());
}

}  // namespace heft
