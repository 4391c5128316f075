#include "core/teach/feature_store.h"

#include "core/error.h"
#include "core/teach/descriptor.h"

#include <opencv2/core.hpp>

#include <cstdio>
#include <filesystem>

namespace heft {

namespace {

constexpr int kFormat = 1;
enum Col { XL, YL, XR, SIZE, ANGLE, OCTAVE, RESPONSE, X, Y, Z, LABEL, TRAJECTORY, COLS };

void writeSnapshot(cv::FileStorage& fs, const Snapshot& s) {
    cv::Mat info(int(s.features.size()), COLS, CV_64F);
    for (int i = 0; i < info.rows; ++i) {
        const auto& f = s.features[size_t(i)];
        double* r = info.ptr<double>(i);
        r[XL] = f.feature.left.pt.x, r[YL] = f.feature.left.pt.y, r[XR] = f.feature.xRight;
        r[SIZE] = f.feature.left.size, r[ANGLE] = f.feature.left.angle, r[OCTAVE] = f.feature.left.octave;
        r[RESPONSE] = f.feature.left.response;
        r[X] = f.feature.position_m.x(), r[Y] = f.feature.position_m.y(), r[Z] = f.feature.position_m.z();
        r[LABEL] = double(int(f.label)), r[TRAJECTORY] = double(f.trajectoryId);
    }
    fs << "{" << "number" << s.number << "frame" << double(s.frame) << "time_s" << s.time_s << "features" << info
       << "descriptors" << s.descriptors << "}";
}

Snapshot readSnapshot(const cv::FileNode& n, const std::string& path) {
    Snapshot s;
    s.number = int(n["number"]);
    s.frame = int64_t(double(n["frame"]));
    s.time_s = double(n["time_s"]);
    cv::Mat info;
    n["features"] >> info;
    n["descriptors"] >> s.descriptors;
    if (info.rows != s.descriptors.rows || (info.rows && (info.cols != COLS || s.descriptors.cols != kSiftDescriptorSize)))
        throw Error(path + ": snapshot " + std::to_string(s.number) + " is malformed");
    for (int i = 0; i < info.rows; ++i) {
        const double* r = info.ptr<double>(i);
        SnapshotFeature f;
        f.feature.left = cv::KeyPoint(float(r[XL]), float(r[YL]), float(r[SIZE]), float(r[ANGLE]), float(r[RESPONSE]),
                                      int(r[OCTAVE]));
        f.feature.right = f.feature.left;
        f.feature.right.pt.x = float(r[XR]);
        f.feature.xRight = float(r[XR]);
        f.feature.position_m = Eigen::Vector3d(r[X], r[Y], r[Z]);
        f.label = FeatureLabel(int(r[LABEL]));
        f.trajectoryId = int64_t(r[TRAJECTORY]);
        s.features.push_back(f);
    }
    return s;
}

}  // namespace

ArmFeatures armFeaturesFrom(const std::vector<Snapshot>& snapshots, const std::string& source) {
    ArmFeatures a;
    a.source = source;
    a.snapshots = int(snapshots.size());
    for (const auto& s : snapshots)
        for (size_t i = 0; i < s.features.size(); ++i)
            if (s.features[i].label == FeatureLabel::Arm) {
                a.descriptors.push_back(s.descriptors.row(int(i)));
                a.groups.push_back(s.features[i].trajectoryId);
                a.positions_m.push_back(s.features[i].feature.position_m.cast<float>());
                a.snapshotOf.push_back(s.number);
            }
    return a;
}

FeatureStore FeatureStore::load(const std::string& path) {
    FeatureStore store;
    if (!std::filesystem::exists(path)) return store;
    cv::FileStorage fs;
    try {
        fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    } catch (const cv::Exception&) {
    }
    if (!fs.isOpened() || fs["heft_feature_store"].empty())
        throw Error(path + " is not a Heft feature database (left untouched)");
    if (int(fs["heft_feature_store"]) > kFormat)
        throw Error(path + " was written by a newer Heft (format " + std::to_string(int(fs["heft_feature_store"])) + ")");
    try {
        cv::FileNode arm = fs["arm"];
        if (!arm.empty()) {
            ArmFeatures a;
            arm["descriptors"] >> a.descriptors;
            std::vector<double> g;
            arm["groups"] >> g;
            for (double v : g) a.groups.push_back(int64_t(v));
            cv::Mat pos;
            arm["positions"] >> pos;
            std::vector<int> snap;
            arm["snapshot_of"] >> snap;
            if (pos.rows == a.descriptors.rows && pos.cols == 3 && snap.size() == size_t(pos.rows)) {
                for (int i = 0; i < pos.rows; ++i)
                    a.positions_m.emplace_back(pos.at<float>(i, 0), pos.at<float>(i, 1), pos.at<float>(i, 2));
                a.snapshotOf = snap;
            }
            a.source = std::string(arm["source"]);
            a.snapshots = int(arm["snapshots"]);
            store.arm = std::move(a);
        }
        for (const auto& o : fs["objects"]) {
            TaughtObject obj;
            obj.name = std::string(o["name"]);
            for (const auto& s : o["snapshots"]) obj.snapshots.push_back(readSnapshot(s, path));
            store.objects.push_back(std::move(obj));
        }
    } catch (const cv::Exception& e) {
        throw Error(path + ": unreadable feature database (" + e.msg + ")");
    }
    return store;
}

void FeatureStore::save(const std::string& path) const {
    std::string tmp = path + ".tmp";
    {
        cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
        if (!fs.isOpened()) throw Error("cannot write " + tmp);
        fs << "heft_feature_store" << kFormat << "descriptor_size" << kSiftDescriptorSize;
        if (arm) {
            std::vector<double> g(arm->groups.begin(), arm->groups.end());
            cv::Mat pos(int(arm->positions_m.size()), 3, CV_32F);
            for (int i = 0; i < pos.rows; ++i)
                for (int k = 0; k < 3; ++k) pos.at<float>(i, k) = arm->positions_m[size_t(i)][k];
            fs << "arm" << "{" << "source" << arm->source << "snapshots" << arm->snapshots << "descriptors"
               << arm->descriptors << "groups" << g << "positions" << pos << "snapshot_of" << arm->snapshotOf << "}";
        }
        fs << "objects" << "[";
        for (const auto& o : objects) {
            fs << "{" << "name" << o.name << "snapshots" << "[";
            for (const auto& s : o.snapshots) writeSnapshot(fs, s);
            fs << "]" << "}";
        }
        fs << "]";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw Error("cannot replace " + path + ": " + ec.message());
}

TaughtObject* FeatureStore::object(const std::string& name) {
    for (auto& o : objects)
        if (o.name == name) return &o;
    return nullptr;
}

}  // namespace heft
