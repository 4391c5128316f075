#include "core/db/db_json.h"
#include "core/io/json_text.h"

#include "core/db/schema.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/json_strict.h"
#include "core/teach/descriptor.h"

#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

namespace heft::db {

namespace {

using nlohmann::json;

constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<uint8_t>& in) {
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t v = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                     (i + 2 < in.size() ? uint32_t(in[i + 2]) : 0);
        out += kB64[v >> 18 & 63];
        out += kB64[v >> 12 & 63];
        out += i + 1 < in.size() ? kB64[v >> 6 & 63] : '=';
        out += i + 2 < in.size() ? kB64[v & 63] : '=';
    }
    return out;
}

std::vector<uint8_t> unbase64(const std::string& in, const std::string& what) {
    std::vector<uint8_t> out;
    uint32_t v = 0;
    int bits = 0;
    for (char c : in) {
        const char* p = c ? std::strchr(kB64, c) : nullptr;
        if (!p) {
            if (c == '=') break;
            throw Error("\"" + what + "\" is not base64");
        }
        v = v << 6 | uint32_t(p - kB64);
        bits += 6;
        if (bits >= 8) bits -= 8, out.push_back(uint8_t(v >> bits & 0xff));
    }
    return out;
}

std::string pngBase64(const cv::Mat& m) {
    if (m.empty()) return "";
    std::vector<uint8_t> buf;
    cv::imencode(".png", m, buf);
    return base64(buf);
}

// jt[key] as an image (base64 PNG); empty when the key is absent or empty, unless `required`.
cv::Mat fromPngBase64(const json& jt, const char* key, int flags, bool required) {
    const auto it = jt.find(key);
    if (it == jt.end() || it->is_null()) {
        if (required) throw Error(std::string("\"") + key + "\" is missing: it holds the image (base64 PNG)");
        return {};
    }
    if (!it->is_string()) throw Error(std::string("\"") + key + "\" must be a base64 PNG in a string");
    const std::string& s = it->get_ref<const std::string&>();
    if (s.empty()) {
        if (required) throw Error(std::string("\"") + key + "\" is empty: it must hold the image (base64 PNG)");
        return {};
    }
    std::vector<uint8_t> buf = unbase64(s, key);
    cv::Mat m;
    try {
        if (!buf.empty()) m = cv::imdecode(buf, flags);
    } catch (const cv::Exception&) {
        m.release();  // said below, in Heft's words
    }
    if (m.empty())
        throw Error(std::string("\"") + key + "\" (" + std::to_string(buf.size()) +
                    " bytes) does not decode as a PNG image");
    return m;
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// A number an export holds: finite (JSON has no infinity, but 1e999 parses as one), or null
// where the value may be unknown.
double finite(const json& v, const std::string& what, bool nullable) {
    if (nullable && v.is_null()) return double(NAN);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw Error("\"" + what + "\" must be a finite number" + (nullable ? " or null" : "") + ", not " +
                    jsonText(v).substr(0, 40));
    return v.get<double>();
}

double numOr(const json& j, const char* key) {
    auto it = j.find(key);
    return it == j.end() ? double(NAN) : finite(*it, key, true);
}

json featureJson(const SnapshotFeature& f, const float* d) {
    std::vector<float> desc(d, d + kSiftDescriptorSize);
    const auto& p = f.feature;
    return {{"label", featureLabelName(f.label)}, {"trajectory", f.trajectoryId},
            {"left", {p.left.pt.x, p.left.pt.y}}, {"right", {num(p.xRight), num(p.right.pt.y)}},
            {"size", p.left.size}, {"angle", p.left.angle}, {"octave", p.left.octave}, {"response", p.left.response},
            {"position_m", {num(p.position_m.x()), num(p.position_m.y()), num(p.position_m.z())}},
            {"in_workspace", f.inWorkspace}, {"arm_ratio", num(f.armRatio)}, {"arm_match", f.armMatch},
            {"arm_shape", f.armShape}, {"on_arm_trajectory", f.onArmTrajectory},
            {"path_distance_m", num(f.pathDistance_m)}, {"path_frames", f.pathFrames}, {"path_kept", f.pathKept},
            {"path_by_gripper", f.pathByGripper},
            {"refined_away", f.refinedAway}, {"operator_set", f.operatorSet}, {"trajectory_arm_votes", f.trajectoryArmVotes},
            {"trajectory_votes", f.trajectoryVotes}, {"descriptor", desc}};
}

// j[key], a list of exactly n entries: an export edited by hand or cut short is refused, not read past.
const json& listOf(const json& j, const char* key, size_t n) {
    const json& a = j.at(key);
    if (!a.is_array() || a.size() != n)
        throw Error(std::string("\"") + key + "\" must be a list of " + std::to_string(n) + " values, not " +
                    jsonText(a).substr(0, 40));
    return a;
}

FeatureLabel labelFromName(const std::string& n) {
    for (auto l : {FeatureLabel::Arm, FeatureLabel::Object, FeatureLabel::Background})
        if (n == featureLabelName(l)) return l;
    throw Error("unknown feature label '" + n + "'");
}

SnapshotFeature featureFromJson(const json& j, float* d) {
    SnapshotFeature f;
    f.label = labelFromName(j.at("label").get<std::string>());
    f.trajectoryId = j.value("trajectory", int64_t(0));
    auto& p = f.feature;
    const json& l = listOf(j, "left", 2);
    p.left = cv::KeyPoint(l[0].get<float>(), l[1].get<float>(), j.at("size").get<float>(), j.at("angle").get<float>(),
                          j.at("response").get<float>(), j.at("octave").get<int>());
    p.right = p.left;
    const json& r = listOf(j, "right", 2);
    if (!r[0].is_null()) p.xRight = r[0].get<float>(), p.right.pt = {p.xRight, r[1].get<float>()};
    const json& x = listOf(j, "position_m", 3);
    auto c = [&](int k) { return finite(x[size_t(k)], "position_m", true); };
    p.position_m = Eigen::Vector3d(c(0), c(1), c(2));
    f.inWorkspace = j.value("in_workspace", true), f.armMatch = j.value("arm_match", false);
    f.armShape = j.value("arm_shape", false), f.onArmTrajectory = j.value("on_arm_trajectory", false);
    f.pathKept = j.value("path_kept", true), f.refinedAway = j.value("refined_away", false);
    f.operatorSet = j.value("operator_set", false), f.pathByGripper = j.value("path_by_gripper", false);
    f.armRatio = float(numOr(j, "arm_ratio")), f.pathDistance_m = float(numOr(j, "path_distance_m"));
    f.pathFrames = j.value("path_frames", int16_t(0));
    f.trajectoryArmVotes = j.value("trajectory_arm_votes", int16_t(0));
    f.trajectoryVotes = j.value("trajectory_votes", int16_t(0));
    const json& desc = j.at("descriptor");
    if (!desc.is_array() || desc.size() != size_t(kSiftDescriptorSize))
        throw Error("a descriptor has " + std::to_string(desc.size()) + " values; Heft uses " +
                    std::to_string(kSiftDescriptorSize) + "-value SIFT descriptors");
    for (int k = 0; k < kSiftDescriptorSize; ++k) {
        d[k] = desc[size_t(k)].get<float>();
        if (!std::isfinite(d[k])) throw Error("descriptor value " + std::to_string(k) + " is not a finite number");
    }
    return f;
}

}  // namespace

void writeJson(const DatabaseContents& c, const std::string& path) {
    json j;
    j["heft_database"] = kJsonFormat;
    j["schema_version"] = currentSchemaVersion();
    j["descriptor"] = {{"type", "sift"}, {"length", kSiftDescriptorSize}};
    j["arm_session"] = c.armSession;
    j["objects"] = json::array();
    for (const auto& o : c.objects) j["objects"].push_back({{"name", o.name}, {"notes", o.notes}, {"created", o.created}});
    j["sessions"] = json::array();
    for (const auto& s : c.sessions) {
        json js = {{"id", s.id}, {"kind", sessionKindName(s.kind)}, {"object", s.object}, {"source", s.source},
                   {"parameters", s.parameters}, {"started", s.started}, {"ended", s.ended}, {"frames", s.frames},
                   {"frame_rate_hz", s.frameRate_hz}, {"snapshots", json::array()}};
        for (const auto& snap : s.snapshots) {
            json jn = {{"number", snap.number}, {"frame", snap.frame}, {"time_s", snap.time_s},
                       {"image_size", {snap.imageSize.width, snap.imageSize.height}}, {"features", json::array()}};
            for (size_t i = 0; i < snap.features.size(); ++i)
                jn["features"].push_back(featureJson(snap.features[i], snap.descriptors.ptr<float>(int(i))));
            if (!snap.imageJpeg.empty()) jn["image_jpeg_base64"] = base64(snap.imageJpeg);
            if (snap.cameraFromGripper) {
                const Eigen::Vector3d t = snap.cameraFromGripper->translation();
                const Eigen::Quaterniond q(snap.cameraFromGripper->linear());
                jn["gripper_pose"] = {{"position_m", {t.x(), t.y(), t.z()}}, {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
            }
            js["snapshots"].push_back(std::move(jn));
        }
        j["sessions"].push_back(std::move(js));
    }
    j["test_images"] = json::array();
    for (const auto& t : c.testImages) {
        json classes = json::object();
        for (const auto& [v, cl] : t.classes) classes[std::to_string(v)] = {{"kind", cl.kind}, {"object", cl.object}};
        j["test_images"].push_back({{"name", t.name}, {"source", t.source}, {"calibration", t.calibration},
                                    {"left_png", pngBase64(t.left)}, {"right_png", pngBase64(t.right)},
                                    {"labels_png", pngBase64(t.labels)}, {"classes", classes},
                                    {"labelled_by", t.labelledBy}});
    }
    j["experiments"] = json::array();
    for (const auto& e : c.experiments)
        j["experiments"].push_back(
            {{"name", e.name}, {"created", e.created}, {"parameters", e.parameters}, {"result", e.result}});
    j["rgbd_views"] = json::array();
    for (const auto& v : c.rgbdViews) {
        auto rows = [](const cv::Mat& m) {
            json a = json::array();
            for (int r = 0; r < m.rows; ++r) a.push_back(std::vector<float>(m.ptr<float>(r), m.ptr<float>(r) + m.cols));
            return a;
        };
        j["rgbd_views"].push_back({{"object", v.object}, {"created", v.created}, {"source", v.source},
                                   {"orientation", v.orientation}, {"position_m", {v.x_m, v.y_m, v.z_m}},
                                   {"gray", rows(v.gray)}, {"cycolor", rows(v.color)}, {"image_jpeg_png", pngBase64(v.image)}});
    }
    // Names and paths that are not UTF-8 (a recording from another system) become U+FFFD.
    writeFileAtomically(path, jsonText(j));
}

namespace {

// A snapshot's "gripper_pose": {"position_m": [x, y, z], "orientation_wxyz": [w, x, y, z]}.
Eigen::Isometry3d gripperPoseFromJson(const json& j) {
    const json& p = listOf(j, "position_m", 3);
    const json& q = listOf(j, "orientation_wxyz", 4);
    for (const json* v : {&p, &q})
        for (const auto& x : *v)
            if (!x.is_number() || !std::isfinite(x.get<double>())) throw Error("\"gripper_pose\" must hold finite numbers");
    Eigen::Quaterniond o(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    if (std::abs(o.norm() - 1) > 1e-3) throw Error("\"gripper_pose\": orientation_wxyz is not a unit quaternion");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = o.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    return T;
}

}  // namespace

DatabaseContents readJson(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot read");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Strict: a key given twice is refused (nlohmann would keep the last one without a word).
    std::optional<json> parsed = parseJsonStrict(text, path);
    if (!parsed) {
        std::string why;  // where and why, e.g. a number too large for a double (1e999)
        try {
            const json again = json::parse(text);  // throws where parseJsonStrict gave up, saying why
            (void)again;
        } catch (const json::exception& e) {
            why = e.what();
        }
        throw Error(path + " is not a Heft database export: it is not JSON" + (why.empty() ? "" : " (" + why + ")"));
    }
    if (!parsed->is_object() || !parsed->contains("heft_database"))
        throw Error(path + " is not a Heft database export (JSON with \"heft_database\")");
    json& j = *parsed;
    if (!j["heft_database"].is_number_integer())
        throw Error(path + ": \"heft_database\" must be the export format's number");
    if (j["heft_database"].get<int>() > kJsonFormat)
        throw Error(path + " was exported by a newer Heft (format " + j["heft_database"].dump() + ")");
    DatabaseContents c;
    std::string where;  // the entry being read, for the message
    try {
        const json& d = j.at("descriptor");
        if (d.value("type", "") != "sift" || d.value("length", 0) != kSiftDescriptorSize)
            throw Error("its descriptors are " + d.dump() + ", Heft uses sift of length " +
                        std::to_string(kSiftDescriptorSize));
        c.armSession = j.value("arm_session", int64_t(0));
        for (const auto& o : j.at("objects"))
            c.objects.push_back({0, o.at("name").get<std::string>(), o.value("notes", ""), o.value("created", "")});
        for (const auto& js : j.at("sessions")) {
            SessionRecord s;
            s.id = js.at("id").get<int64_t>();
            where = "session " + std::to_string(s.id) + ": ";
            s.kind = sessionKindFromName(js.at("kind").get<std::string>());
            s.object = js.value("object", ""), s.source = js.value("source", "");
            s.parameters = js.value("parameters", "{}"), s.started = js.at("started").get<std::string>();
            s.ended = js.value("ended", ""), s.frames = js.value("frames", int64_t(0));
            s.frameRate_hz = js.value("frame_rate_hz", 0.0);
            for (const auto& jn : js.at("snapshots")) {
                Snapshot snap;
                snap.number = jn.at("number").get<int>(), snap.frame = jn.at("frame").get<int64_t>();
                where = "session " + std::to_string(s.id) + " snapshot " + std::to_string(snap.number) + ": ";
                if (!jn.at("time_s").is_number()) throw Error("\"time_s\" must be a number of seconds");
                snap.time_s = jn.at("time_s").get<double>();
                const json& size = listOf(jn, "image_size", 2);
                snap.imageSize = cv::Size(size[0].get<int>(), size[1].get<int>());
                const json& fs = jn.at("features");
                if (!fs.is_array()) throw Error("\"features\" must be a list");
                snap.descriptors.create(int(fs.size()), kSiftDescriptorSize, CV_32F);
                for (size_t i = 0; i < fs.size(); ++i)
                    snap.features.push_back(featureFromJson(fs[i], snap.descriptors.ptr<float>(int(i))));
                if (jn.contains("image_jpeg_base64"))
                    snap.imageJpeg = unbase64(jn.at("image_jpeg_base64").get<std::string>(), "image_jpeg_base64");
                if (jn.contains("gripper_pose")) snap.cameraFromGripper = gripperPoseFromJson(jn.at("gripper_pose"));
                s.snapshots.push_back(std::move(snap));
            }
            c.sessions.push_back(std::move(s));
        }
        for (const auto& jt : j.value("test_images", json::array())) {
            TestImage t;
            t.name = jt.at("name").get<std::string>(), t.source = jt.value("source", "");
            where = "test image '" + t.name + "': ";
            t.calibration = jt.value("calibration", "");
            t.left = fromPngBase64(jt, "left_png", cv::IMREAD_COLOR, true);
            t.right = fromPngBase64(jt, "right_png", cv::IMREAD_COLOR, false);
            t.labels = fromPngBase64(jt, "labels_png", cv::IMREAD_GRAYSCALE, false);
            for (auto it = jt.at("classes").begin(); it != jt.at("classes").end(); ++it) {
                int value = -1;
                const std::string& k = it.key();
                auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), value);
                if (ec != std::errc() || end != k.data() + k.size() || value < 0 || value > 255)
                    throw Error("class '" + k + "' is not a label value 0-255");
                t.classes[value] = {it->value("kind", ""), it->value("object", "")};
            }
            t.labelledBy = jt.value("labelled_by", "");
            c.testImages.push_back(std::move(t));
        }
        for (const auto& jv : j.value("rgbd_views", json::array())) {
            RgbdViewRecord v;
            v.object = jv.at("object").get<std::string>(), v.created = jv.value("created", "");
            v.source = jv.value("source", ""), v.orientation = jv.value("orientation", "radial");
            where = "RGB-D view of '" + v.object + "': ";
            const json& p = listOf(jv, "position_m", 3);
            v.x_m = finite(p[0], "position_m", false), v.y_m = finite(p[1], "position_m", false);
            v.z_m = finite(p[2], "position_m", false);
            auto mat = [](const json& rows, int cols, const std::string& what) {
                if (!rows.is_array() || rows.empty()) throw Error("the " + what + " descriptors must be a non-empty list");
                cv::Mat m(int(rows.size()), cols, CV_32F);
                for (int r = 0; r < m.rows; ++r) {
                    auto row = rows[size_t(r)].get<std::vector<float>>();
                    if (int(row.size()) != cols) throw Error("an RGB-D " + what + " descriptor does not have " + std::to_string(cols) + " values");
                    std::copy(row.begin(), row.end(), m.ptr<float>(r));
                }
                return m;
            };
            v.gray = mat(jv.at("gray"), 128, "Gray-SIFT");
            v.color = mat(jv.at("cycolor"), 32, "CyColor");
            if (v.color.rows != v.gray.rows) throw Error("it has " + std::to_string(v.gray.rows) + " Gray-SIFT but " +
                                                         std::to_string(v.color.rows) + " CyColor descriptors");
            v.image = fromPngBase64(jv, "image_jpeg_png", cv::IMREAD_COLOR, false);
            c.rgbdViews.push_back(std::move(v));
        }
        where.clear();
        for (const auto& je : j.value("experiments", json::array()))
            c.experiments.push_back({0, je.at("name").get<std::string>(), je.value("created", ""),
                                     je.value("parameters", "{}"), je.at("result").get<std::string>()});
    } catch (const json::exception& e) {
        throw Error(path + ": " + where + "malformed Heft export (" + e.what() + ")");
    } catch (const Error& e) {
        throw Error(path + ": " + where + e.what());
    }
    return c;
}

}  // namespace heft::db
