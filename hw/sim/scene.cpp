#include "hw/sim/scene.h"

#include "core/error.h"
#include "core/io/yaml_file.h"

#include <opencv2/core.hpp>

#include <filesystem>

namespace heft::hw::sim {

namespace {

class Reader {
public:
    explicit Reader(std::string path) : path_(std::move(path)) {}
    std::vector<double> numbers(const cv::FileNode& n, const std::string& key, size_t count) const {
        if (n[key].empty()) fail(key, "is missing");
        std::vector<double> v;
        try {
            n[key] >> v;
        } catch (const cv::Exception&) {
            fail(key, "is not a list of numbers");
        }
        if (v.size() != count) fail(key, "must have " + std::to_string(count) + " numbers");
        return v;
    }
    double number(const cv::FileNode& n, const std::string& key) const {
        if (n[key].empty() || (!n[key].isReal() && !n[key].isInt())) fail(key, "is missing or not a number");
        return double(n[key]);
    }
    Eigen::Vector3d vec3(const cv::FileNode& n, const std::string& key) const {
        auto v = numbers(n, key, 3);
        return {v[0], v[1], v[2]};
    }
    Eigen::Vector2d vec2(const cv::FileNode& n, const std::string& key) const {
        auto v = numbers(n, key, 2);
        return {v[0], v[1]};
    }
    cv::FileNode section(const cv::FileStorage& fs, const std::string& key) const {
        cv::FileNode n = fs[key];
        if (n.empty() || !n.isMap()) fail(key, "section is missing");
        return n;
    }
    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw Error(path_ + ": scene entry '" + key + "' " + what);
    }

private:
    std::string path_;
};

}  // namespace

SceneDescription SceneDescription::load(const std::string& path) {
    if (!std::filesystem::exists(path)) throw Error(path + ": scene file not found");
    cv::FileStorage fs = openYamlFile(path, "scene file");
    Reader r(path);
    SceneDescription s;
    s.path = path;
    if (!fs["texture_seed"].empty()) s.textureSeed = unsigned(int(fs["texture_seed"]));
    auto cam = r.section(fs, "camera");
    s.cameraPosition = r.vec3(cam, "position");
    s.cameraLookAt = r.vec3(cam, "look_at");
    if (!cam["background_colour"].empty()) s.backgroundColour = r.vec3(cam, "background_colour");
    auto table = r.section(fs, "table");
    s.tableCentre = r.vec2(table, "centre");
    s.tableSize = r.vec2(table, "size");
    s.tableEdgeHeight = r.number(table, "edge_height");
    if (!table["contrast"].empty()) s.tableContrast = r.number(table, "contrast");
    if (!table["colour"].empty()) s.tableColour = r.vec3(table, "colour");
    auto wall = r.section(fs, "wall");
    s.wallY = r.number(wall, "y");
    s.wallX = r.vec2(wall, "x_range");
    s.wallZ = r.vec2(wall, "z_range");
    auto tiles = r.vec2(wall, "tiles");
    if (!wall["poster_fill"].empty()) s.posterFill = r.number(wall, "poster_fill");
    s.wallTilesX = std::max(1, int(tiles.x())), s.wallTilesZ = std::max(1, int(tiles.y()));
    cv::FileNode bg = fs["background"];
    if (!bg.empty()) {
        if (!bg.isSeq()) r.fail("background", "must be a list");
        int i = 0;
        for (const auto& item : bg) {
            BackgroundItem b;
            std::string type;
            item["type"] >> type;
            std::string key = "background[" + std::to_string(i++) + "]";
            b.centre = r.vec2(item, "centre");
            if (type == "box") {
                b.type = BackgroundItem::Type::Box;
                b.size = r.vec3(item, "size");
            } else if (type == "cylinder") {
                b.type = BackgroundItem::Type::Cylinder;
                b.radius = r.number(item, "radius");
                b.height = r.number(item, "height");
            } else {
                r.fail(key + ".type", "must be box or cylinder, got '" + type + "'");
            }
            if (!item["yaw_deg"].empty()) b.yaw_deg = r.number(item, "yaw_deg");
            s.background.push_back(b);
        }
    }
    auto arm = r.section(fs, "arm");
    s.armBase = r.vec3(arm, "base");
    s.shoulderHeight = r.number(arm, "shoulder_height");
    s.upperLength = r.number(arm, "upper_length");
    s.foreLength = r.number(arm, "fore_length");
    s.wristLength = r.number(arm, "wrist_length");
    s.linkWidth = r.number(arm, "link_width");
    auto grip = r.section(fs, "gripper");
    s.palm = r.vec3(grip, "palm");
    s.fingerLength = r.number(grip, "finger_length");
    s.fingerThickness = r.number(grip, "finger_thickness");
    s.fingerDepth = r.number(grip, "finger_depth");
    if (!grip["object_gap"].empty()) s.objectGap = r.number(grip, "object_gap");
    if (s.objectGap < 0 || s.objectGap > s.fingerLength - 0.01)
        r.fail("gripper.object_gap", "must be between 0 and finger_length - 1 cm");
    if (!grip["finger_texture"].empty()) {
        std::string t = std::string(grip["finger_texture"]);
        if (t != "plain" && t != "photo") r.fail("gripper.finger_texture", "must be plain or photo, got '" + t + "'");
        s.fingersTextured = t == "photo";
    }
    auto obj = r.section(fs, "object");
    s.cubeSize = r.number(obj, "cube_size");
    s.canRadius = r.number(obj, "can_radius");
    s.canHeight = r.number(obj, "can_height");
    auto motion = r.section(fs, "path");
    s.pathCentre = r.vec3(motion, "centre");
    s.pathSide = r.number(motion, "side");
    auto ws = r.section(fs, "workspace");
    s.workspaceMin = r.vec3(ws, "min");
    s.workspaceMax = r.vec3(ws, "max");
    s.maxSpeed_mps = r.number(ws, "max_speed");
    auto dis = r.section(fs, "distractor");
    s.distractorCentre = r.vec3(dis, "centre");
    s.distractorRadius = r.number(dis, "radius");
    auto marker = r.section(fs, "marker");
    s.markerSize = r.vec2(marker, "size");
    if (s.cubeSize <= 0 || s.canRadius <= 0 || s.canHeight <= 0) r.fail("object", "sizes must be positive");
    if (s.pathSide <= 0) r.fail("path.side", "must be positive");
    if ((s.workspaceMax - s.workspaceMin).minCoeff() <= 0) r.fail("workspace", "max must exceed min");
    return s;
}

}  // namespace heft::hw::sim
