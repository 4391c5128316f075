// heft extract / extract-eval: table-top objects cut out of a point cloud (paper 2, III-A), and the
// segmentation scored against the file's per-point ground truth (mOSD convention).
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/error.h"
#include "core/rgbd/table_top.h"

#include <cstdio>

namespace heft::app {

namespace {

Extraction extractFrom(const Args& args, hw::Settings& settings, Cloud& cloud) {
    applySettings(settings, args);
    if (args.has("method")) settings.registry().set("extract.method", args.require("method"));  // checked like --set
    cloud = loadPcd(args.require("cloud"));
    return extractTableTop(cloud, settings.extract);
}

nlohmann::json extractionJson(const Extraction& e, const Cloud& cloud, const std::string& method) {
    nlohmann::json clusters = nlohmann::json::array();
    for (const auto& c : e.clusters)
        clusters.push_back({{"id", c.id}, {"points", c.points}, {"centroid", {c.centroid.x(), c.centroid.y(), c.centroid.z()}}});
    return {{"plane", {{"coefficients", e.plane}, {"inliers", e.planeInliers}}}, {"clusters", clusters},
            {"method", method}, {"points", cloud.xyz.size()}, {"valid_points", cloud.validPoints()}, {"ms", e.ms}};
}

}  // namespace

int runExtract(int argc, char** argv) {
    Args args = argsFor("extract", argc, argv);
    hw::Settings settings;
    Cloud cloud;
    Extraction e = extractFrom(args, settings, cloud);
    writeJson(extractionJson(e, cloud, settings.extract.method), args.require("json"));
    if (args.has("labels-out")) savePcdWithLabels(cloud, e.labels, args.require("labels-out"));
    std::printf("plane %.3f %.3f %.3f %.3f (%zu voxels), %zu clusters, %.0f ms\n", e.plane[0], e.plane[1], e.plane[2],
                e.plane[3], e.planeInliers, e.clusters.size(), e.ms);
    return 0;
}

int runExtractEval(int argc, char** argv) {
    Args args = argsFor("extract-eval", argc, argv);
    hw::Settings settings;
    Cloud cloud;
    Extraction e = extractFrom(args, settings, cloud);
    if (cloud.labels.empty()) throw Error(args.require("cloud") + ": has no 'label' field to score against");
    SegmentationScore parts = scoreSegmentation(cloud.labels, e.labels, false);
    SegmentationScore whole = scoreSegmentation(cloud.labels, e.labels, true);
    nlohmann::json doc = extractionJson(e, cloud, settings.extract.method);
    doc["objects"] = parts.objects, doc["segments"] = parts.segments, doc["recall50"] = parts.recall50;
    doc["precision50"] = parts.precision50, doc["mean_best_iou"] = parts.meanBestIou;
    doc["merged_objects"] = {{"objects", whole.objects}, {"recall50", whole.recall50}, {"precision50", whole.precision50},
                             {"mean_best_iou", whole.meanBestIou}};
    writeJson(doc, args.require("json"));
    std::printf("%d objects, %d segments: recall50 %.2f, precision50 %.2f, mean best IoU %.2f (%s)\n", parts.objects,
                parts.segments, parts.recall50, parts.precision50, parts.meanBestIou, settings.extract.method.c_str());
    return 0;
}

}  // namespace heft::app
