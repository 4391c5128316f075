#include "core/recog/object_frame.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace heft {

namespace {

// The rigid transform taking p to q for most pairs (RANSAC over triples, then refitted to the
// inliers); false when fewer than `minInliers` agree within `tol`.
bool fitRigid(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q, double tol, int minInliers,
              Eigen::Isometry3d& out, std::vector<bool>& inlier) {
    const long n = long(p.size());
    if (n < minInliers || n < 3) return false;
    auto inliers = [&](const Eigen::Matrix4d& T) {
        std::vector<long> in;
        for (long i = 0; i < n; ++i)
            if ((T.topLeftCorner<3, 3>() * p[size_t(i)] + T.topRightCorner<3, 1>() - q[size_t(i)]).norm() < tol) in.push_back(i);
        return in;
    };
    auto fit = [&](const std::vector<long>& idx) {
        Eigen::Matrix3Xd a(3, long(idx.size())), b(3, long(idx.size()));
        for (size_t k = 0; k < idx.size(); ++k) a.col(long(k)) = p[size_t(idx[k])], b.col(long(k)) = q[size_t(idx[k])];
        return Eigen::Matrix4d(Eigen::umeyama(a, b, false));
    };
    std::mt19937 rng(2011u);
    std::uniform_int_distribution<long> pick(0, n - 1);
    std::vector<long> best;
    for (int it = 0; it < 300; ++it) {
        long a = pick(rng), b = pick(rng), c = pick(rng);
        if (a == b || b == c || a == c) continue;
        if (std::abs((p[size_t(a)] - p[size_t(b)]).norm() - (q[size_t(a)] - q[size_t(b)]).norm()) > 2 * tol) continue;
        auto in = inliers(fit({a, b, c}));
        if (in.size() > best.size()) best = std::move(in);
    }
    if (int(best.size()) < minInliers) return false;
    Eigen::Matrix4d T = fit(best);
    auto in = inliers(T);
    if (int(in.size()) < minInliers) return false;
    out = Eigen::Isometry3d(T);
    inlier.assign(size_t(n), false);
    for (long i : in) inlier[size_t(i)] = true;
    return true;
}

}  // namespace

int alignSnapshotsPerObject(db::ObjectFeatureSet& set, const ObjectFrameParams& params) {
    const size_t rows = set.positions_m.size();
    if (rows != set.objectOf.size() || rows != set.snapshotOf.size() || rows != set.pointOf.size()) return 0;
    // object -> snapshot -> rows with a 3D position
    std::map<int, std::map<int64_t, std::vector<size_t>>> byObject;
    for (size_t r = 0; r < rows; ++r)
        if (set.positions_m[r].allFinite()) byObject[set.objectOf[r]][set.snapshotOf[r]].push_back(r);
    int merged = 0;
    for (auto& [object, snapshots] : byObject) {
        if (snapshots.size() < 2) continue;
        int64_t ref = snapshots.begin()->first;
        for (const auto& [s, r] : snapshots)
            if (r.size() > snapshots[ref].size()) ref = s;
        std::map<int64_t, std::pair<Eigen::Vector3d, int>> model;  // point -> sum of aligned sightings, count
        // Sightings of points the model already has count only where they agree with the fit.
        auto addToModel = [&](const std::vector<size_t>& r, const Eigen::Isometry3d& T, const std::set<int64_t>& outliers) {
            for (size_t i : r) {
                if (outliers.count(set.pointOf[i])) continue;
                auto& m = model[set.pointOf[i]];
                if (m.second == 0) m.first.setZero();
                m.first += T * set.positions_m[i].cast<double>(), ++m.second;
            }
        };
        std::map<int64_t, Eigen::Isometry3d> pose{{ref, Eigen::Isometry3d::Identity()}};
        std::set<int64_t> unaligned;  // tried, no transform agreed: each stays its own view
        addToModel(snapshots[ref], Eigen::Isometry3d::Identity(), {});
        while (true) {
            // The unaligned snapshot sharing most points with the model goes next.
            int64_t next = 0;
            size_t bestShared = 0;
            for (const auto& [s, r] : snapshots) {
                if (pose.count(s) || unaligned.count(s)) continue;
                size_t shared = 0;
                for (size_t i : r) shared += model.count(set.pointOf[i]);
                if (shared > bestShared) bestShared = shared, next = s;
            }
            if (int(bestShared) < params.min_shared) break;
            std::vector<Eigen::Vector3d> p, q;
            std::vector<int64_t> ids;
            for (size_t i : snapshots[next]) {
                auto it = model.find(set.pointOf[i]);
                if (it == model.end()) continue;
                p.push_back(set.positions_m[i].cast<double>());
                q.push_back(it->second.first / it->second.second);
                ids.push_back(set.pointOf[i]);
            }
            Eigen::Isometry3d T;
            std::vector<bool> inlier;
            if (fitRigid(p, q, params.tolerance_m, params.min_shared, T, inlier)) {
                std::set<int64_t> outliers;
                for (size_t k = 0; k < ids.size(); ++k)
                    if (!inlier[k]) outliers.insert(ids[k]);
                pose[next] = T;
                addToModel(snapshots[next], T, outliers);
                ++merged;
            } else {
                unaligned.insert(next);
            }
        }
        for (const auto& [s, T] : pose) {
            if (s == ref) continue;
            for (size_t i : snapshots[s]) {
                set.positions_m[i] = (T * set.positions_m[i].cast<double>()).cast<float>();
                set.snapshotOf[i] = ref;
            }
        }
    }
    return merged;
}

}  // namespace heft
