#include "hw/experiments/radial_shapes_experiment.h"

#include "core/rgbd/rgbd_classifier.h"
#include "core/rgbd/rgbd_pipeline.h"

#include <nlohmann/json.hpp>

#include <opencv2/imgproc.hpp>

#include <cstdio>

namespace heft::hw::experiments {

namespace {

// One of the artificial shapes, drawn as a camera would see it, with its object mask and the
// keypoints along its outline.
struct ShapeImage {
    cv::Mat image, mask;
    std::vector<cv::KeyPoint> keypoints;
};

// Large shapes, small keypoints: each descriptor sees a nearly straight piece of outline (a SIFT
// descriptor of a pure edge is very sensitive to its curvature).
ShapeImage drawShape(const std::string& n) {
    const int S = 1000, F = 5;  // canvas, and shape coordinates in units of S / 200
    // Drawn 4x larger and reduced: smooth, anti-aliased outlines (jagged ones would be texture).
    const int K = 2;
    cv::Mat big = cv::Mat::zeros(S * K, S * K, CV_8UC1);
    cv::Point c(S * K / 2, S * K / 2);
    const int U = F * K / 2;  // pixels of `big` per unit of the 400-unit layout
    if (n == "circle") cv::circle(big, c, 120 * U, 255, cv::FILLED);
    if (n == "donut") cv::circle(big, c, 120 * U, 255, cv::FILLED), cv::circle(big, c, 55 * U, 0, cv::FILLED);
    if (n == "square") cv::rectangle(big, cv::Rect(80 * U, 80 * U, 240 * U, 240 * U), 255, cv::FILLED);
    if (n == "rectangle") cv::rectangle(big, cv::Rect(40 * U, 120 * U, 320 * U, 160 * U), 255, cv::FILLED);
    if (n == "arbitrary") {
        std::vector<cv::Point> p = {{90, 80}, {300, 60}, {330, 200}, {250, 230}, {310, 330}, {120, 320}, {160, 200}};
        for (auto& q : p) q *= U;
        cv::fillPoly(big, std::vector<std::vector<cv::Point>>{p}, 255);
    }
    cv::Mat cover, shape;
    // Turned off the pixel grid (an axis-aligned edge is a degenerate SIFT input), reduced.
    cv::warpAffine(big, big, cv::getRotationMatrix2D(cv::Point2f(float(c.x), float(c.y)), 23.0, 1.0), big.size());
    cv::resize(big, cover, cv::Size(S, S), 0, 0, cv::INTER_AREA);
    shape = cover > 127;
    cv::Mat img(S, S, CV_8UC3);
    for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) {
            double a = cover.at<uint8_t>(y, x) / 255.0;
            img.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(255 * (1 - a) + 40 * a), uint8_t(255 * (1 - a) + 170 * a),
                                                uint8_t(255 * (1 - a) + 60 * a));
        }
    // A camera's blur and noise.
    cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
    cv::Mat noise(img.size(), CV_16SC3);
    cv::RNG(7).fill(noise, cv::RNG::NORMAL, 0, 3);
    img.convertTo(img, CV_16SC3);
    img += noise;
    img.convertTo(img, CV_8UC3);
    cv::Mat mask;
    cv::dilate(shape, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(31, 31)));
    // Fill the donut's hole in the mask: the object's outline is what the RGB-D cut gives.
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(mask, contours, -1, 255, cv::FILLED);
    // Keypoints along the shape's outline (its only texture), every 12 px; small (8 px: a
    // SIFT descriptor spans 6 sizes), so that each sees a piece of edge, not the whole shape.
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(shape.clone(), outline, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    std::vector<cv::KeyPoint> kps;
    for (const auto& c : outline)
        for (size_t i = 0; i < c.size(); i += 12) kps.emplace_back(cv::Point2f(float(c[i].x), float(c[i].y)), 3.f);
    return {img, mask, kps};
}

// The Gray-SIFT signatures' histogram intersections between every pair of shapes (reported as a
// table too), and the range off the diagonal.
ShapeIntersections intersectionTable(const std::vector<std::string>& names, const std::vector<ObjectView>& views,
                                     RgbdFeatureParams fp, ExperimentProgress& progress) {
    fp.vocabulary_gray = std::min(fp.vocabulary_gray, 12);  // one material, few distinct edges: a small vocabulary
    RgbdClassifier classifier(fp);
    for (size_t i = 0; i < names.size(); ++i) classifier.addView(names[i], views[i]);
    classifier.build();
    ShapeIntersections out;
    out.orientation = fp.orientation;
    char cell[64];
    progress.report(fp.orientation + " orientation, histogram intersection (%):");
    std::snprintf(cell, sizeof cell, "%12s", "");
    std::string header = cell;
    for (const auto& n : names) std::snprintf(cell, sizeof cell, " %10s", n.c_str()), header += cell;
    progress.report(header);
    for (size_t i = 0; i < names.size(); ++i) {
        std::vector<double> row;
        std::snprintf(cell, sizeof cell, "%12s", names[i].c_str());
        std::string line = cell;
        auto hi = classifier.signature(views[i], RgbdFeature::Gray);
        for (size_t j = 0; j < names.size(); ++j) {
            double s = histogramIntersection(hi, classifier.signature(views[j], RgbdFeature::Gray));
            row.push_back(s);
            std::snprintf(cell, sizeof cell, " %10.0f", 100 * s), line += cell;
            if (i != j) out.offDiagonalMin = std::min(out.offDiagonalMin, s), out.offDiagonalMax = std::max(out.offDiagonalMax, s);
        }
        progress.report(line);
        out.matrix.push_back(row);
    }
    for (const auto& v : views) out.keypoints.push_back(v.keypoints.size());
    return out;
}

}  // namespace

RadialShapesResult runRadialShapes(const Settings& settings, const ExperimentHooks& hooks) {
    ExperimentProgress progress(hooks, "radial-shapes", 0);
    RadialShapesResult result;
    result.shapes = {"arbitrary", "circle", "donut", "square", "rectangle"};
    std::vector<ObjectView> views[2];
    for (const auto& n : result.shapes) {
        const ShapeImage shape = drawShape(n);
        std::vector<cv::KeyPoint> kps = shape.keypoints;
        for (int k = 0; k < 2; ++k) {
            RgbdFeatureParams fp = settings.rgbd;
            fp.orientation = k == 0 ? "local" : "radial";
            views[k].push_back(extractObjectView(shape.image, shape.mask, fp, &kps));
        }
    }
    for (int k = 0; k < 2; ++k) {
        RgbdFeatureParams fp = settings.rgbd;
        fp.orientation = k == 0 ? "local" : "radial";
        result.orientations.push_back(intersectionTable(result.shapes, views[k], fp, progress));
    }
    return result;
}

nlohmann::json toJson(const RadialShapesResult& r) {
    nlohmann::json doc = {{"shapes", r.shapes}};
    for (const ShapeIntersections& o : r.orientations)
        doc[o.orientation] = {{"matrix", o.matrix}, {"off_diagonal_min", o.offDiagonalMin},
                              {"off_diagonal_max", o.offDiagonalMax}, {"keypoints", o.keypoints}};
    doc["paper"] = {{"local_range", {0.86, 1.0}}, {"radial_range", {0.10, 0.85}}};
    return doc;
}

}  // namespace heft::hw::experiments
