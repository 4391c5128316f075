// learn-image: an object learned from one image (--image), or every image of a folder
// (--images DIR: the names from the file names, a mask NAME.mask.png beside an image if present,
// one transaction per chunk, the images it refuses listed, the recognition index written once).
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/image_folder.h"
#include "app/json_file.h"
#include "app/recognition_output.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/index_file.h"
#include "core/recog/recognizer.h"
#include "core/sift_features.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

namespace heft::app {

namespace {

namespace fs = std::filesystem;
using db::ObjectDatabase;

// The learned image as kept in the database: at most 512 px on its longer side (the layout check
// reads 16 x 16 cells of it; the object browser shows it), JPEG at quality 90.
std::vector<unsigned char> pictureJpeg(const cv::Mat& image) {
    constexpr double kPictureSide_px = 512;
    const double s = std::min(1.0, kPictureSide_px / std::max(image.cols, image.rows));
    cv::Mat small;
    cv::resize(image, small, cv::Size(), s, s, cv::INTER_AREA);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
    return jpeg;
}

// An image's mask, read and checked against the image's size (throws heft::Error naming the file).
cv::Mat readMask(const std::string& path, const cv::Mat& image) {
    cv::Mat mask = readImage(path, cv::IMREAD_GRAYSCALE);
    if (mask.size() != image.size())
        throw Error(path + ": the mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) + ", the image " +
                    std::to_string(image.cols) + "x" + std::to_string(image.rows));
    return mask;
}

// The object's view: SIFT in the mask (or the whole image, which is then kept for the layout
// check, core/recog/layout.h), at most learn.max_features of them, spread over the object.
// Throws heft::Error naming the image when too few features are found.
Snapshot learnedView(const cv::Mat& image, const cv::Mat& mask, const hw::Settings& settings, const std::string& imagePath) {
    ImageFeatures features = SiftExtractor(settings.sift).extract(image);
    Snapshot view;
    view.imageSize = image.size();
    std::vector<int> inMask;
    std::vector<cv::KeyPoint> inMaskPoints;
    for (size_t i = 0; i < features.keypoints.size(); ++i) {
        const cv::KeyPoint& k = features.keypoints[i];
        if (!mask.empty() && mask.at<uint8_t>(cv::Point(int(k.pt.x), int(k.pt.y))) == 0) continue;
        inMask.push_back(int(i)), inMaskPoints.push_back(k);
    }
    std::vector<int> kept;
    for (int j : strongestSpread(inMaskPoints, settings.learn.max_features, settings.learn.spread_cells))
        kept.push_back(inMask[size_t(j)]);
    for (int i : kept) {
        const cv::KeyPoint& k = features.keypoints[size_t(i)];
        SnapshotFeature f;
        f.feature.left = f.feature.right = k;
        f.feature.xRight = NAN;
        f.feature.position_m = Eigen::Vector3d::Constant(NAN);
        f.trajectoryId = int64_t(i);
        f.label = FeatureLabel::Object;
        view.features.push_back(f);
    }
    if (view.features.size() < 4)
        throw Error(imagePath + ": only " + std::to_string(view.features.size()) +
                    " SIFT features in the object's region; nothing was stored");
    if (mask.empty()) view.imageJpeg = pictureJpeg(image);
    view.descriptors.create(int(kept.size()), features.descriptors.cols, CV_32F);
    for (size_t i = 0; i < kept.size(); ++i) features.descriptors.row(kept[i]).copyTo(view.descriptors.row(int(i)));
    return view;
}

ObjectDatabase::OtherSessions othersOf(const Args& args) {
    return args.has("add") ? ObjectDatabase::OtherSessions::Keep : ObjectDatabase::OtherSessions::Replace;
}

void refuseTaught(const ObjectDatabase& database, const std::string& name, const Args& args) {
    if (database.taught(name) && !args.has("replace") && !args.has("add"))
        throw Error(database.path() + " already holds an object named '" + name +
                    "' (--replace re-teaches it, --add adds this view)");
}

int learnOne(const Args& args, const hw::Settings& settings) {
    std::string name = args.require("name"), imagePath = args.require("image");
    if (name.empty()) throw Error("--name needs a name");
    cv::Mat image = readPhoto(imagePath);
    cv::Mat mask = args.has("mask") ? readMask(args.require("mask"), image) : cv::Mat();
    ObjectDatabase database(args.require("db"), ObjectDatabase::Access::ReadWrite);
    refuseTaught(database, name, args);
    const Snapshot view = learnedView(image, mask, settings, imagePath);
    database.storeSession({db::SessionKind::Image, name, imagePath, settings.json(), 1, 0}, {view}, othersOf(args));
    std::printf("learned '%s' from %s: %zu features -> %s\n", name.c_str(), imagePath.c_str(), view.features.size(),
                database.path().c_str());
    return 0;
}

// A folder's images and the masks beside them: NAME.mask.png is the mask of NAME.* (not an image
// to learn); a mask without its image, and a second image of one name, are refused.
struct FolderImage {
    fs::path image, mask;
    std::string name;
};
std::vector<FolderImage> folderImages(const std::string& dir, std::vector<SkippedEntry>& refused) {
    const std::vector<fs::path> files = imagesIn(dir, refused);
    std::map<std::string, fs::path> masks;
    for (const auto& f : files)
        if (f.stem().extension() == ".mask") masks[f.stem().stem().string()] = f;
    std::vector<FolderImage> out;
    std::set<std::string> names;
    for (const auto& f : files) {
        if (f.stem().extension() == ".mask") continue;
        const std::string name = f.stem().string();
        if (!names.insert(name).second) {
            refused.push_back({f.string(), "another image of the folder has the name '" + name + "'"});
            continue;
        }
        auto m = masks.find(name);
        out.push_back({f, m == masks.end() ? fs::path() : m->second, name});
        if (m != masks.end()) masks.erase(m);
    }
    for (const auto& [name, mask] : masks) refused.push_back({mask.string(), "a mask without its image '" + name + ".*'"});
    return out;
}

// learn-image --images DIR: every image learned in this one process, stored `chunk` images to a
// transaction (a killed run keeps the chunks it committed), then the index built once.
int learnFolder(const Args& args, const hw::Settings& settings) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const std::string dir = args.require("images");
    const int chunk = args.getInt("chunk", 25);
    if (chunk < 1 || chunk > 10000) throw Error("--chunk must be 1 to 10000 images (one transaction each)");
    std::vector<SkippedEntry> refused;
    const std::vector<FolderImage> images = folderImages(dir, refused);
    ObjectDatabase database(args.require("db"), ObjectDatabase::Access::ReadWrite);
    std::vector<ObjectDatabase::SessionToStore> pending;
    nlohmann::json learned = nlohmann::json::array();
    int64_t features = 0;
    auto flush = [&] {
        database.storeSessions(pending, othersOf(args));
        pending.clear();
    };
    for (size_t k = 0; k < images.size(); ++k) {
        const FolderImage& f = images[k];
        try {
            refuseTaught(database, f.name, args);
            cv::Mat image = readPhoto(f.image.string());
            cv::Mat mask = f.mask.empty() ? cv::Mat() : readMask(f.mask.string(), image);
            Snapshot view = learnedView(image, mask, settings, f.image.string());
            features += int64_t(view.features.size());
            learned.push_back({{"name", f.name}, {"image", f.image.string()}, {"features", view.features.size()},
                               {"mask", f.mask.empty() ? nlohmann::json() : nlohmann::json(f.mask.string())}});
            pending.push_back({{db::SessionKind::Image, f.name, f.image.string(), settings.json(), 1, 0}, {std::move(view)}});
        } catch (const Error& e) {  // one bad image among many: named, and the others learned
            refused.push_back({f.image.string(), e.what()});
        }
        if (int(pending.size()) >= chunk) flush();
        progress("learn-image: image " + std::to_string(k + 1) + "/" + std::to_string(images.size()) + " (" +
                 std::to_string(learned.size()) + " learned, " + std::to_string(refused.size()) + " refused)");
    }
    if (!pending.empty()) flush();
    progressDone();
    for (const auto& r : refused)  // the reason names the file where it came from reading it
        std::fprintf(stderr, "heft learn-image: refused %s\n",
                     (r.reason.rfind(r.file, 0) == 0 ? r.reason : r.file + ": " + r.reason).c_str());
    const double learn_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (learned.empty()) throw Error(dir + ": no image was learned (" + std::to_string(refused.size()) + " refused)");
    // The feature store and the recognition index, once for the whole batch (recognize then opens
    // them instead of reading and indexing the database).
    const auto ti = Clock::now();
    openRecognizer(database, settings.recog);
    const double index_s = std::chrono::duration<double>(Clock::now() - ti).count();
    nlohmann::json refusedJson = nlohmann::json::array();
    for (const auto& r : refused) refusedJson.push_back({{"file", r.file}, {"reason", r.reason}});
    if (args.has("json"))
        writeJson({{"folder", dir}, {"database", database.path()}, {"learned", learned}, {"refused", refusedJson},
                   {"features", features}, {"objects_in_database", database.objects().size()},
                   {"timings_s", {{"learn", learn_s}, {"index", index_s}}}},
                  args.require("json"));
    std::printf("learned %zu images of %s (%lld features, %.1f s), %zu refused; index written in %.1f s -> %s\n",
                learned.size(), dir.c_str(), (long long)features, learn_s, refused.size(), index_s, database.path().c_str());
    return 0;
}

}  // namespace

int runLearnImage(int argc, char** argv) {
    Args args = argsFor("learn-image", argc, argv);
    args.refuseTogether("replace", "add");
    args.refuseTogether("images", "image");
    args.refuseTogether("images", "name");
    args.refuseTogether("images", "mask");
    hw::Settings settings;
    applySettings(settings, args);
    return args.has("images") ? learnFolder(args, settings) : learnOne(args, settings);
}

}  // namespace heft::app
