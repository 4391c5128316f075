#include "core/recog/object_frame.h"

#include "core/recog/rigid_ransac.h"

#include <map>
#include <random>
#include <set>

namespace heft {

int alignSnapshotsPerObject(db::ObjectFeatureSet& set, const ObjectFrameParams& params) {
    const size_t rows = set.positions_m.size();
    if (rows != set.objectOf.size() || rows != set.snapshotOf.size() || rows != set.pointOf.size()) return 0;
    // object -> snapshot -> rows with a 3D position
    std::map<int, std::map<int64_t, std::vector<size_t>>> byObject;
    for (size_t r = 0; r < rows; ++r)
        if (set.positions_m[r].allFinite()) byObject[set.objectOf[r]][set.snapshotOf[r]].push_back(r);
    constexpr int kIterations = 300;  // few shared points: ample
    std::mt19937 rng(2011u);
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
            std::vector<size_t> rowsShared;
            for (size_t i : snapshots[next])
                if (model.count(set.pointOf[i])) rowsShared.push_back(i);
            Eigen::Matrix3Xd p(3, long(rowsShared.size())), q(3, long(rowsShared.size()));
            for (size_t k = 0; k < rowsShared.size(); ++k) {
                const auto& m = model.at(set.pointOf[rowsShared[k]]);
                p.col(long(k)) = set.positions_m[rowsShared[k]].cast<double>();
                q.col(long(k)) = m.first / m.second;
            }
            RigidFit fit;
            if (fitRigidRansac(p, q, params.tolerance_m, kIterations, rng, fit) && int(fit.inliers.size()) >= params.min_shared) {
                std::set<int64_t> outliers;
                for (size_t i : rowsShared) outliers.insert(set.pointOf[i]);
                for (long k : fit.inliers) outliers.erase(set.pointOf[rowsShared[size_t(k)]]);
                const Eigen::Isometry3d& T = fit.transform;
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
