// An aspects result read back from its JSON: the inverse of toJson(AspectsResult), key for key,
// so that the window plots a saved run from the same typed result it plots a fresh one from.
#include "hw/experiments/aspects_experiment.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <type_traits>

namespace heft::hw::experiments {

namespace {

class Reader {
public:
    Reader(const nlohmann::json& j, std::string where) : j_(j), where_(std::move(where)) {
        if (!j_.is_object()) throw Error(where_ + ": not a JSON object");
    }
    const nlohmann::json& at(const char* key) const {
        auto it = j_.find(key);
        if (it == j_.end()) throw Error(where_ + ": no \"" + key + "\"");
        return *it;
    }
    template <class T>
    T get(const char* key) const {
        const nlohmann::json& v = at(key);
        if constexpr (std::is_same_v<T, std::string>) {
            if (!v.is_string()) throw Error(where_ + ": \"" + key + "\" is not text");
        } else if constexpr (std::is_same_v<T, bool>) {
            if (!v.is_boolean()) throw Error(where_ + ": \"" + key + "\" is not true or false");
        } else if (!v.is_number()) {
            throw Error(where_ + ": \"" + key + "\" is not a number");
        }
        return v.get<T>();
    }
    std::optional<double> optional(const char* key) const {
        if (at(key).is_null()) return std::nullopt;
        return get<double>(key);
    }
    const nlohmann::json& array(const char* key) const {
        const nlohmann::json& v = at(key);
        if (!v.is_array()) throw Error(where_ + ": \"" + key + "\" is not a list");
        return v;
    }
    bool has(const char* key) const { return j_.contains(key); }
    const std::string& where() const { return where_; }

private:
    const nlohmann::json& j_;
    std::string where_;
};

AspectsMotion& motionNamed(AspectsResult& r, const std::string& motion) {
    for (auto& m : r.motions)
        if (m.motion == motion) return m;
    r.motions.push_back({});
    r.motions.back().motion = motion;
    return r.motions.back();
}

AspectsView viewFrom(const Reader& row) {
    AspectsView v;
    v.motion = row.get<std::string>("motion"), v.object = row.get<std::string>("object");
    v.yaw_deg = row.get<double>("yaw_deg"), v.pitch_deg = row.get<double>("pitch_deg");
    v.detected = row.optional("detected");
    v.falseFraction = row.get<double>("false");
    v.objectFeatures = row.get<int>("object_features"), v.falseMatches = row.get<int>("false_matches");
    v.poseError_mm = row.optional("pose_error_mm"), v.poseError_deg = row.optional("pose_error_deg");
    if (row.has("inliers")) v.inliers = row.get<int>("inliers");
    v.falseInliers = row.get<int>("false_inliers");
    v.falseBesideDetection = row.get<int>("false_beside_detection");
    v.falseWithoutDetection = row.get<int>("false_without_detection");
    return v;
}

AspectsObjectSummary summaryFrom(const Reader& s) {
    AspectsObjectSummary o;
    o.motion = s.get<std::string>("motion"), o.object = s.get<std::string>("object");
    o.minDetectedOverYaw = s.optional("min_detected_over_yaw");
    o.snapshots = s.get<size_t>("snapshots"), o.grasps = s.get<size_t>("grasps");
    o.minDetectedAtPitch0 = s.optional("min_detected_over_yaw_at_pitch_0");
    o.minDetectedAtPitch0Confirmable = s.optional("min_detected_over_yaw_at_pitch_0_confirmable");
    o.levelViewsTooFewFeatures = s.get<int>("level_views_too_few_features");
    o.medianPoseError_mm = s.optional("median_pose_error_mm"), o.medianPoseError_deg = s.optional("median_pose_error_deg");
    o.posedViews = s.get<size_t>("posed_views");
    return o;
}

}  // namespace

AspectsResult aspectsFromJson(const nlohmann::json& doc, const std::string& what) {
    if (!doc.is_object() || doc.value("experiment", nlohmann::json()) != "aspects")
        throw Error(what + " is not a result of `heft experiment aspects`");
    const Reader top(doc, what);
    AspectsResult r;
    r.options.objects = top.get<int>("objects");
    r.options.yawStep_deg = top.get<double>("yaw_step_deg");
    r.options.pitches_deg.clear();
    for (const auto& p : top.array("pitches_deg")) {
        if (!p.is_number()) throw Error(what + ": \"pitches_deg\" holds something that is not an angle");
        r.options.pitches_deg.push_back(p.get<double>());
    }
    r.options.grasps.clear();
    for (size_t k = 0; k < top.array("grasps").size(); ++k) {
        const Reader g(top.array("grasps")[k], what + ": grasps[" + std::to_string(k) + "]");
        r.options.grasps.push_back({g.get<double>("yaw_deg"), g.get<double>("pitch_deg")});
    }
    r.options.views = top.get<std::string>("views");
    r.seed = top.get<int>("seed"), r.stereoMode = top.get<std::string>("stereo_mode");
    r.nativeRate = top.get<bool>("native_rate"), r.turnIntervalFrames = top.get<int>("turn_interval_frames");
    r.textures = top.get<std::string>("textures");
    for (size_t k = 0; k < top.array("rows").size(); ++k) {
        AspectsView v = viewFrom(Reader(top.array("rows")[k], what + ": rows[" + std::to_string(k) + "]"));
        motionNamed(r, v.motion).views.push_back(std::move(v));
    }
    for (size_t k = 0; k < top.array("summary").size(); ++k) {
        const Reader s(top.array("summary")[k], what + ": summary[" + std::to_string(k) + "]");
        AspectsMotion& m = motionNamed(r, s.get<std::string>("motion"));
        if (s.get<std::string>("object") != "all") {
            m.objects.push_back(summaryFrom(s));
            continue;
        }
        m.detected = s.get<double>("detected"), m.falseRate = s.get<double>("false");
        m.maxFalsePerView = s.get<double>("max_false_per_view");
    }
    r.options.motions.clear();
    for (const auto& m : r.motions) r.options.motions.push_back(m.motion);
    if (top.has("testset")) r.testset = top.get<std::string>("testset");
    if (top.has("databases")) {
        const nlohmann::json& d = top.at("databases");
        if (!d.is_object()) throw Error(what + ": \"databases\" is not an object");
        for (const auto& [motion, path] : d.items()) {
            if (!path.is_string()) throw Error(what + ": databases." + motion + " is not a path");
            r.databases[motion] = path.get<std::string>();
        }
    }
    return r;
}

}  // namespace heft::hw::experiments
