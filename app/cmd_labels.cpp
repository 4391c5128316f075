// heft labels: test images and their ground-truth labels as files (PNG masks + JSON), and the
// agreement of two labellings at the images' SIFT features.
#include "app/command_args.h"
#include "app/commands.h"
#include "core/io/image_file.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/label/label_files.h"
#include "core/label/manual_database.h"
#include "core/sift_features.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>
#include <map>

namespace heft::app {

namespace {

int exportCommand(const Args& args) {
    db::ObjectDatabase database(args.require("db"), db::ObjectDatabase::Access::ReadOnly);
    int n = exportLabels(database.testImages(true), args.require("out"));
    std::cout << n << " labelled images written to " << args.require("out") << '\n';
    return 0;
}

int importCommand(const Args& args) {
    std::string path = args.require("db");
    std::vector<LabelFile> files = readLabelFiles(args.require("dir"));
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite);
    std::map<std::string, int64_t> idOf;
    for (const auto& img : database.testImages(false)) idOf[img.name] = img.id;
    std::vector<db::LabelWrite> writes;
    for (auto& f : files) {
        auto it = idOf.find(f.image);
        if (it == idOf.end()) throw Error(path + " has no test image named '" + f.image + "' (nothing was imported)");
        writes.push_back({it->second, f.mask, f.classes, f.labelledBy.empty() ? "imported" : f.labelledBy});
    }
    database.setLabels(writes);  // one transaction: all or none
    std::cout << writes.size() << " label masks imported into " << path << '\n';
    return 0;
}

int addCommand(const Args& args) {
    std::string path = args.require("db"), imagePath = args.require("image");
    db::TestImage img;
    img.left = readImageFile(imagePath, cv::IMREAD_COLOR);
    if (img.left.empty()) throw Error(imagePath + ": missing or not an image");
    if (args.has("right")) {
        img.right = readImageFile(args.require("right"), cv::IMREAD_COLOR);
        if (img.right.size() != img.left.size()) throw Error(args.require("right") + ": missing, or not the left image's size");
    }
    img.name = args.get("name", std::filesystem::path(imagePath).stem().string());
    img.source = imagePath;
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite);
    database.addTestImage(img);
    std::cout << "test image '" << img.name << "' added to " << path << '\n';
    return 0;
}

// Per image (by name) of --db, the fraction of its SIFT features whose class agrees with --truth's.
int agreeCommand(const Args& args, const hw::Settings& settings) {
    db::ObjectDatabase labelled(args.require("db"), db::ObjectDatabase::Access::ReadOnly);
    db::ObjectDatabase truth(args.require("truth"), db::ObjectDatabase::Access::ReadOnly);
    std::map<std::string, db::TestImage> truthOf;
    for (auto& t : truth.testImages(true)) truthOf[t.name] = std::move(t);
    nlohmann::json images = nlohmann::json::array();
    size_t agree = 0, total = 0;
    for (const auto& img : labelled.testImages(true)) {
        auto it = truthOf.find(img.name);
        if (img.labels.empty() || it == truthOf.end() || it->second.labels.empty()) continue;
        ImageFeatures f = SiftExtractor(settings.sift).extract(img.left);
        std::vector<cv::Point2f> pts;
        for (const auto& k : f.keypoints) pts.push_back(k.pt);
        double a = labelAgreement(img.labels, it->second.labels, pts);
        agree += size_t(std::lround(a * double(pts.size()))), total += pts.size();
        images.push_back({{"image", img.name}, {"features", pts.size()}, {"agreement", a}});
        std::printf("%s: %zu features, %.1f%% agree\n", img.name.c_str(), pts.size(), 100 * a);
    }
    if (images.empty()) throw Error("no image is labelled in both databases (by name)");
    nlohmann::json doc = {{"images", images}, {"features", total}, {"agreement", total ? double(agree) / double(total) : 1.0}};
    if (args.has("json")) writeJson(doc, args.require("json"));
    return 0;
}

// Snapshots of a taught object as test images to segment by hand (the manual baseline).
int snapshotsCommand(const Args& args) {
    db::ObjectDatabase source(args.require("from"), db::ObjectDatabase::Access::ReadOnly);
    auto images = snapshotImagesFor(source, args.require("object"), args.getInt("count", 6));
    db::ObjectDatabase set(args.require("db"), db::ObjectDatabase::Access::ReadWrite);
    for (const auto& t : images) set.addTestImage(t);
    std::cout << images.size() << " snapshots of '" << args.require("object") << "' added to " << args.require("db") << '\n';
    return 0;
}

int manualCommand(const Args& args) {
    db::ObjectDatabase source(args.require("from"), db::ObjectDatabase::Access::ReadOnly);
    db::ObjectDatabase set(args.require("db"), db::ObjectDatabase::Access::ReadOnly);
    db::ObjectDatabase out(args.require("out"), db::ObjectDatabase::Access::ReadWrite);
    int n = buildManualDatabase(source, set.testImages(true), out);
    std::cout << n << " hand-segmented snapshots written to " << args.require("out") << '\n';
    return 0;
}

}  // namespace

int runLabels(int argc, char** argv) {
    if (argc < 2) throw Error("heft labels needs export, import, add, agree, snapshots or manual");
    std::string sub = argv[1];
    Args args = argsFor("labels", argc, argv, 2);
    hw::Settings settings;
    applySettings(settings, args);  // --set and --params are checked for every sub-command, before any work
    if (sub == "export") return exportCommand(args);
    if (sub == "import") return importCommand(args);
    if (sub == "add") return addCommand(args);
    if (sub == "agree") return agreeCommand(args, settings);
    if (sub == "snapshots") return snapshotsCommand(args);
    if (sub == "manual") return manualCommand(args);
    throw Error("unknown labels command '" + sub + "' (export, import, add, agree, snapshots, manual)");
}

}  // namespace heft::app
