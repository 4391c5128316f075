// rgbd-teach and rgbd-recognize: paper 2's teaching path. An RGB-D capture (the simulated rig,
// a PCD cloud with a camera image, or a TUM RGB-D pair) is cut into table-top objects; the
// operator names one and it joins the object database; recognition names every object of a scene
// and gives its 3D position.
#include "app/command_args.h"
#include "app/commands.h"
#include "core/io/image_file.h"
#include "app/common.h"
#include "app/experiment_rgbd.h"
#include "app/json_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/io/yaml_file.h"
#include "core/rgbd/rgbd_database.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace heft::app {

namespace {

using Clock = std::chrono::steady_clock;

struct Capture {
    RgbdFrame frame;
    std::string source;
    std::optional<hw::sim::RgbdCapture> sim;  // ground truth, for the summary only
};

// The high-resolution camera and its pose relative to the depth sensor (OpenCV YAML):
// camera_matrix (3x3), image_width, image_height, R and T (X_camera = R X_depth + T), depth_focal.
void loadRgbdCalibration(const std::string& path, RgbdFrame& f) {
    cv::FileStorage fs = openYamlFile(path, "RGB-D calibration");
    cv::Mat K, R, T;
    fs["camera_matrix"] >> K;
    fs["R"] >> R;
    fs["T"] >> T;
    int w = 0, h = 0;
    fs["image_width"] >> w;
    fs["image_height"] >> h;
    if (K.rows != 3 || K.cols != 3 || w <= 0 || h <= 0)
        throw Error(path + ": needs camera_matrix (3x3), image_width and image_height");
    K.convertTo(K, CV_64F);
    f.camera = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), cv::Size(w, h)};
    f.imageFromCloud = Eigen::Isometry3d::Identity();
    // Either may be left out (identity rotation, no offset); one that is there must have its shape.
    if (!R.empty() && (R.rows != 3 || R.cols != 3)) throw Error(path + ": R must be 3x3");
    if (!T.empty() && T.total() != 3) throw Error(path + ": T must be 3x1 (metres)");
    if (!R.empty()) {
        R.convertTo(R, CV_64F);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) f.imageFromCloud.linear()(i, j) = R.at<double>(i, j);
    }
    if (!T.empty()) {
        T.convertTo(T, CV_64F);
        for (int i = 0; i < 3; ++i) f.imageFromCloud.translation()(i) = T.at<double>(i);
    }
    double depthFocal = 0;
    fs["depth_focal"] >> depthFocal;
    f.depthFocal_px = depthFocal > 0 ? depthFocal : 525.0;
}

// A TUM RGB-D pair: colour PNG and 16-bit depth PNG (5000 per metre) of one registered camera.
void loadTum(const std::string& rgbPath, const std::string& depthPath, const std::string& intrinsics, RgbdFrame& f) {
    cv::Mat rgb = readImageFile(rgbPath, cv::IMREAD_COLOR), depth = readImageFile(depthPath, cv::IMREAD_UNCHANGED);
    if (rgb.empty()) throw Error(rgbPath + ": missing or not an image");
    if (depth.empty()) throw Error(depthPath + ": missing or not an image");
    if (depth.type() != CV_16UC1) throw Error(depthPath + ": a TUM depth image is 16-bit grey (5000 per metre)");
    if (depth.size() != rgb.size()) throw Error(depthPath + ": not the size of " + rgbPath);
    double fx = 525, fy = 525, cx = 319.5, cy = 239.5;  // TUM's default intrinsics
    if (!intrinsics.empty() && std::sscanf(intrinsics.c_str(), "%lf,%lf,%lf,%lf", &fx, &fy, &cx, &cy) != 4)
        throw Error("--intrinsics: '" + intrinsics + "' is not fx,fy,cx,cy");
    if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy)))
        throw Error("--intrinsics: the focal lengths must be positive and every value finite");
    Cloud& c = f.cloud;
    c.width = depth.cols, c.height = depth.rows;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int y = 0; y < depth.rows; ++y)
        for (int x = 0; x < depth.cols; ++x) {
            double z = depth.at<uint16_t>(y, x) / 5000.0;
            c.xyz.push_back(z > 0 ? Eigen::Vector3f(float((x - cx) * z / fx), float((y - cy) * z / fy), float(z))
                                  : Eigen::Vector3f(nan, nan, nan));
            const cv::Vec3b& p = rgb.at<cv::Vec3b>(y, x);
            c.rgb.push_back({p[2], p[1], p[0]});
        }
    f.image = rgb;
    f.camera = {fx, fy, cx, cy, rgb.size()};
    f.imageFromCloud = Eigen::Isometry3d::Identity();  // registered: the colour camera is the depth camera
    f.depthFocal_px = fx;
}

Capture captureFrom(const Args& args, hw::Settings& settings) {
    Capture c;
    unsigned seed = unsigned(settings.sim.seed);
    if (args.has("sim-object") || args.has("sim-scene")) {
        hw::sim::RgbdSimulator sim(settings.rgbdSim, seed);
        std::vector<hw::sim::PlacedObject> placed;
        if (args.has("sim-object")) {
            int k = args.getInt("sim-object", 0);
            if (k < 0 || k >= int(sim.objects().size()))
                throw Error("--sim-object " + std::to_string(k) + ": the simulated set has objects 0.." +
                            std::to_string(sim.objects().size() - 1));
            placed = sim.trainingScene(k, seed * 7919u + unsigned(k));
            c.source = "simulated RGB-D rig, object " + std::to_string(k) + " (" + sim.objects()[size_t(k)].name + ")";
        } else {
            int s = args.getInt("sim-scene", 0);
            placed = sim.clutteredScene(args.getInt("count", 5), seed * 104729u + unsigned(s));
            c.source = "simulated RGB-D rig, scene " + std::to_string(s);
        }
        c.sim = sim.capture(placed, seed * 131u + 17u);
        c.frame = rgbdFrameOf(*c.sim);
        return c;
    }
    if (args.has("tum-rgb") || args.has("tum-depth")) {
        loadTum(args.require("tum-rgb"), args.require("tum-depth"), args.get("intrinsics", ""), c.frame);
        c.source = "TUM RGB-D " + args.require("tum-rgb");
        return c;
    }
    if (!args.has("cloud"))
        throw Error("give a capture: --sim-object K | --sim-scene S | --cloud FILE.pcd --image IMG --rgbd-calib FILE | "
                    "--tum-rgb RGB.png --tum-depth DEPTH.png");
    c.frame.cloud = loadPcd(args.require("cloud"));
    c.frame.image = readImageFile(args.require("image"), cv::IMREAD_COLOR);
    if (c.frame.image.empty()) throw Error(args.require("image") + ": missing or not an image");
    loadRgbdCalibration(args.require("rgbd-calib"), c.frame);
    if (c.frame.image.size() != c.frame.camera.size)
        throw Error(args.require("image") + ": not the size the calibration " + args.require("rgbd-calib") + " states");
    c.source = args.require("cloud") + " + " + args.require("image");
    return c;
}

}  // namespace

int runRgbdTeach(int argc, char** argv) {
    Args args = argsFor("rgbd-teach", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string path = args.require("db"), name = args.require("name");
    if (name.empty()) throw Error("--name needs the object's name");
    auto t0 = Clock::now();
    Capture c = captureFrom(args, settings);
    RgbdSegmentation seg = segmentObjects(c.frame, settings.extract, settings.rgbd);
    if (seg.segments.empty()) throw Error(c.source + ": no object stands on the table; nothing was learned");
    // The operator names one cluster: --cluster K (1 = the largest), by default the largest.
    std::vector<int> order;
    for (size_t i = 0; i < seg.segments.size(); ++i) order.push_back(int(i));
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        return seg.segments[size_t(a)].cluster.points > seg.segments[size_t(b)].cluster.points;
    });
    int pick = args.getInt("cluster", 1);
    if (pick < 1 || pick > int(order.size()))
        throw Error("--cluster " + std::to_string(pick) + ": the capture has " + std::to_string(order.size()) + " clusters");
    const RgbdSegment& s = seg.segments[size_t(order[size_t(pick - 1)])];
    if (!s.problem.empty()) throw Error(s.problem + "; nothing was learned");
    db::RgbdViewRecord v = rgbdViewRecord(s, c.frame.image, name, c.source, settings.rgbd.orientation);
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite);
    int64_t id = database.addRgbdView(v);
    // Usable: the classifier over everything the database holds, this view included.
    RgbdClassifier classifier = rgbdClassifierOf(database, settings.rgbd);
    double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("learned '%s' from %s: cluster of %zu points at (%.3f %.3f %.3f) m, %zu keypoints (%s orientation); "
                "mask: %s\n  %zu objects in %s; capture to usable object in %.2f s (extraction %.0f ms, features %.0f ms)\n",
                name.c_str(), c.source.c_str(), s.cluster.points, v.x_m, v.y_m, v.z_m, s.view.keypoints.size(),
                v.orientation.c_str(), s.mask.how().c_str(), classifier.names().size(), path.c_str(), seconds,
                seg.extract_ms, seg.features_ms);
    if (args.has("json"))
        writeJson({{"view", id}, {"object", name}, {"clusters", seg.segments.size()}, {"points", s.cluster.points},
                   {"position_m", {v.x_m, v.y_m, v.z_m}}, {"keypoints", s.view.keypoints.size()},
                   {"mask", s.mask.how()}, {"seconds", seconds}},
                  args.require("json"));
    return 0;
}

int runRgbdRecognize(int argc, char** argv) {
    Args args = argsFor("rgbd-recognize", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string feature = args.get("feature", "fused");
    RgbdFeature f = feature == "gray" ? RgbdFeature::Gray : feature == "cycolor" ? RgbdFeature::CyColor : RgbdFeature::Fused;
    if (feature != "gray" && feature != "cycolor" && feature != "fused") throw Error("--feature must be gray, cycolor or fused");
    db::ObjectDatabase database(args.require("db"), db::ObjectDatabase::Access::ReadOnly);
    RgbdClassifier classifier = rgbdClassifierOf(database, settings.rgbd);
    auto t0 = Clock::now();
    Capture c = captureFrom(args, settings);
    RgbdSegmentation seg = segmentObjects(c.frame, settings.extract, settings.rgbd);
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& s : seg.segments) {
        nlohmann::json o = {{"cluster", s.cluster.id}, {"points", s.cluster.points},
                            {"position_m", {s.cluster.centroid.x(), s.cluster.centroid.y(), s.cluster.centroid.z()}}};
        if (!s.problem.empty()) {
            o["object"] = nullptr, o["why"] = s.problem;
        } else {
            RgbdMatch m = classifier.classify(s.view, f);
            o["object"] = classifier.names()[size_t(m.object)];
            o["similarity"] = m.similarity;
            nlohmann::json all = nlohmann::json::object();
            for (size_t i = 0; i < m.similarities.size(); ++i) all[classifier.names()[i]] = m.similarities[i];
            o["similarities"] = all;
            std::printf("cluster %d (%zu points) at (%.3f %.3f %.3f) m: %s (similarity %.2f)\n", s.cluster.id,
                        s.cluster.points, s.cluster.centroid.x(), s.cluster.centroid.y(), s.cluster.centroid.z(),
                        classifier.names()[size_t(m.object)].c_str(), m.similarity);
        }
        if (c.sim) {
            int t = truthOfSegment(*c.sim, seg.extraction, s.cluster.id);
            hw::sim::RgbdSimulator names(settings.rgbdSim, unsigned(settings.sim.seed));
            o["truth"] = t >= 0 ? nlohmann::json(names.objects()[size_t(t)].name) : nlohmann::json(nullptr);
        }
        objects.push_back(o);
    }
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    writeJson({{"source", c.source}, {"feature", feature}, {"orientation", settings.rgbd.orientation},
               {"objects", objects}, {"known_objects", classifier.names()}, {"ms", ms}},
              args.require("json"));
    std::printf("%zu objects found in %s (%.0f ms)\n", seg.segments.size(), c.source.c_str(), ms);
    return 0;
}

}  // namespace heft::app
