#include "core/teach/arm_database.h"
#include "core/teach/snapshot.h"

#include "core/error.h"
#include "core/teach/descriptor.h"

#include <opencv2/flann.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace heft {

void ArmParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_ARM_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void ArmParams::validate() const {
    const std::string prefix = "arm.";
    HEFT_ARM_PARAMS(HEFT_PARAM_CHECK)
}

ArmDatabase::ArmDatabase(cv::Mat descriptors, std::vector<int64_t> groups, ArmParams params)
    : descriptors_(std::move(descriptors)), groups_(std::move(groups)), params_(params) {
    params_.validate();
    if (!groups_.empty() && groups_.size() != size_t(descriptors_.rows))
        throw Error("arm database: " + std::to_string(groups_.size()) + " point ids for " +
                    std::to_string(descriptors_.rows) + " descriptors");
    if (groups_.empty())
        for (int i = 0; i < descriptors_.rows; ++i) groups_.push_back(i);
    if (descriptors_.empty())
        throw Error("the arm feature database is empty: run `heft train-arm` first (with the arm in view)");
    if (descriptors_.cols != kSiftDescriptorSize || descriptors_.type() != CV_32F)
        throw Error("the arm feature database holds " + std::to_string(descriptors_.cols) +
                    "-value descriptors; Heft's SIFT features have " + std::to_string(kSiftDescriptorSize));
    if (!descriptors_.isContinuous()) descriptors_ = descriptors_.clone();
    // Small databases are searched exhaustively: exact, and as fast as a tree at that size.
    if (descriptors_.rows >= 2000)
        index_ = std::make_unique<cv::flann::Index>(descriptors_, cv::flann::KDTreeIndexParams(params_.kd_trees));
    else
        index_ = std::make_unique<cv::flann::Index>(descriptors_, cv::flann::LinearIndexParams());
    mergeCopies();
}

void ArmDatabase::mergeCopies() {
    int n = descriptors_.rows;
    std::vector<int> parent(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) parent[size_t(i)] = i;
    auto root = [&](int i) {
        while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
        return i;
    };
    auto unite = [&](int a, int b) { parent[size_t(root(a))] = root(b); };
    std::unordered_map<int64_t, int> firstOfGroup;
    for (int i = 0; i < n; ++i) {
        auto [it, fresh] = firstOfGroup.emplace(groups_[size_t(i)], i);
        if (!fresh) unite(i, it->second);
    }
    int k = std::min(std::max(2, params_.neighbours), n);
    cv::Mat indices(n, k, CV_32S), distSq(n, k, CV_32F);
    index_->knnSearch(descriptors_, indices, distSq, k, cv::flann::SearchParams(params_.checks));
    float limit = float(params_.same_point_distance * params_.same_point_distance);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < k; ++j) {
            int o = indices.at<int>(i, j);
            if (o >= 0 && o != i && distSq.at<float>(i, j) <= limit) unite(i, o);
        }
    points_ = 0;
    for (int i = 0; i < n; ++i) {
        groups_[size_t(i)] = root(i);
        points_ += root(i) == i;
    }
}

ArmDatabase::ArmDatabase(const ArmFeatures& f, ArmParams params) : ArmDatabase(f.descriptors, f.groups, params) {
    if (f.positions_m.size() == size_t(descriptors_.rows) && f.snapshotOf.size() == f.positions_m.size()) {
        positions_ = f.positions_m;
        snapshotOf_ = f.snapshotOf;
    }
}

ArmDatabase::~ArmDatabase() = default;

std::optional<ArmDatabase::ShapeFrame> ArmDatabase::alignShape(int snapshot, const std::vector<RatioMatch>& matches,
                                                               const std::vector<Eigen::Vector3f>& positions) const {
    if (params_.shape_radius_m <= 0 || positions_.empty()) return std::nullopt;
    std::vector<float> dx, dy, dz;
    for (size_t i = 0; i < matches.size(); ++i) {
        int n = matches[i].nearest;
        if (!isArm(matches[i]) || n < 0 || snapshotOf_[size_t(n)] != snapshot) continue;
        Eigen::Vector3f d = positions[i] - positions_[size_t(n)];
        dx.push_back(d.x()), dy.push_back(d.y()), dz.push_back(d.z());
    }
    if (dx.size() < 3) return std::nullopt;  // too few to trust an offset
    auto median = [](std::vector<float>& v) {
        std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    ShapeFrame f;
    f.snapshot = snapshot;
    f.offset_m = Eigen::Vector3f(median(dx), median(dy), median(dz));
    return f;
}

bool ArmDatabase::onArmShape(const ShapeFrame& frame, const Eigen::Vector3f& p) const {
    float r2 = float(params_.shape_radius_m * params_.shape_radius_m);
    Eigen::Vector3f q = p - frame.offset_m;
    for (size_t i = 0; i < positions_.size(); ++i)
        if (snapshotOf_[i] == frame.snapshot && (positions_[i] - q).squaredNorm() <= r2) return true;
    return false;
}

std::vector<RatioMatch> ArmDatabase::match(const cv::Mat& queries) const {
    std::vector<RatioMatch> out(size_t(queries.rows));
    if (queries.empty()) return out;
    if (queries.cols != kSiftDescriptorSize || queries.type() != CV_32F)
        throw Error("arm database query: expected 128-float SIFT descriptors");
    int k = std::min(std::max(2, params_.neighbours), descriptors_.rows);
    cv::Mat indices(queries.rows, k, CV_32S), distSq(queries.rows, k, CV_32F);
    index_->knnSearch(queries, indices, distSq, k, cv::flann::SearchParams(params_.checks));
    for (int i = 0; i < queries.rows; ++i) {
        RatioMatch& m = out[size_t(i)];
        m.nearest = indices.at<int>(i, 0);
        // FLANN's L2 distances are squared.
        m.nearestDistance = std::sqrt(std::max(0.f, distSq.at<float>(i, 0)));
        if (k < 2) continue;
        // The nearest of another point; when all k neighbours are copies of the nearest point,
        // the k-th distance bounds it from below (the ratio is then at most this, never less).
        int j = 1;
        int64_t g = groups_[size_t(m.nearest)];
        while (j < k - 1 && indices.at<int>(i, j) >= 0 && groups_[size_t(indices.at<int>(i, j))] == g) ++j;
        m.secondDistance = std::sqrt(std::max(0.f, distSq.at<float>(i, j)));
        m.ratio = m.secondDistance > 0 ? m.nearestDistance / m.secondDistance : 1.f;
    }
    return out;
}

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

}  // namespace heft
